; optimal-cost: 7
; cost-model: plan length (no :metric)
; reasoning: the classic tap-less sharing puzzle: 8 litres in the 8-litre jug,
;   split into 4 and 4 using the 5- and 3-litre jugs (no jug at the tap, so only
;   pours). States (j8, j5, j3) from (8,0,0), breadth-first:
;   1 {(3,5,0),(5,0,3)}; 2 {(0,5,3),(3,2,3),(5,3,0)}; 3 {(6,2,0),(2,3,3)};
;   4 {(6,0,2),(2,5,1)}; 5 {(1,5,2),(7,0,1)}; 6 {(1,4,3),(7,1,0)};
;   7 {(4,4,0),(4,1,3)}: (4,4,0) first at depth 7.
(define (problem jugs-p03)
  (:domain jugs)
  (:objects j8 j5 j3 - jug)
  (:init
    (= (capacity j8) 8)
    (= (capacity j5) 5)
    (= (capacity j3) 3)
    (= (amount j8) 8)
    (= (amount j5) 0)
    (= (amount j3) 0))
  (:goal (and (= (amount j8) 4) (= (amount j5) 4))))
