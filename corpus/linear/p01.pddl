; optimal-cost: 6
; cost-model: plan length (no :metric)
; reasoning: the two goal conjuncts use disjoint actions. (<= (heat t2) -3):
;   chill gives -2.5 and a vent then -3.25 (2 actions); vents alone need 4
;   (-3.0), one action cannot reach it. (>= (+ (level t2) (* 2 (heat t1))) 7):
;   with k pumps (+1.5 each), b boosts (step 0.5 * 2^b) and h heats of t1
;   the best value is 1.5k + 2^b * h (boosts first). For k + b + h = 3 the
;   maximum is 4 ((0,2,1), (0,1,2), (2,0,1)) < 7; with 4 actions (0,2,2) and
;   (0,3,1) give 8. Total 2 + 4 = 6.
(define (problem linear-p01)
  (:domain linear)
  (:objects t1 t2 - tank)
  (:init
    (= (level t1) 3)
    (= (level t2) 0)
    (= (heat t1) 0)
    (= (heat t2) 0)
    (= (step) 0.5))
  (:goal (and (>= (+ (level t2) (* 2 (heat t1))) 7) (<= (heat t2) -3.0))))
