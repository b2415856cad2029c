; unsolvable
; cost-model: plan length (no :metric)
; reasoning: capacities 3 and 6; every action keeps each amount a multiple of
;   gcd(3, 6) = 3 (fill/empty set 0 or a capacity, pours move a difference of
;   multiples of 3), so 4 litres never occur. The state space is finite
;   (amounts in {0, 3, 6}), so search terminates and proves it.
(define (problem jugs-p02)
  (:domain jugs)
  (:objects j3 j6 - jug)
  (:init
    (at-tap j3)
    (at-tap j6)
    (= (capacity j3) 3)
    (= (capacity j6) 6)
    (= (amount j3) 0)
    (= (amount j6) 0))
  (:goal (= (amount j6) 4)))
