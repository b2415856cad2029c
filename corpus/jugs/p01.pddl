; optimal-cost: 6
; cost-model: plan length (no :metric)
; reasoning: the Die Hard 3/5 puzzle, 4 litres in the 5-litre jug. States are
;   (j3, j5). Breadth-first: after 1 step {(3,0),(0,5)}; 2 {(0,3),(3,5),(3,2)};
;   3 {(3,3),(0,2)}; 4 {(1,5),(2,0)}; 5 {(1,0),(2,5)}; 6 {(0,1),(3,4)}: 4 first
;   appears in j5 at depth 6: fill j5, pour-fill j5 j3, empty j3, pour-all j5 j3,
;   fill j5, pour-fill j5 j3.
(define (problem jugs-p01)
  (:domain jugs)
  (:objects j3 j5 - jug)
  (:init
    (at-tap j3)
    (at-tap j5)
    (= (capacity j3) 3)
    (= (capacity j5) 5)
    (= (amount j3) 0)
    (= (amount j5) 0))
  (:goal (= (amount j5) 4)))
