; optimal-cost: 7
; cost-model: plan length (no :metric)
; reasoning: goals h1 - h2 >= 7.5, h1 + h2 <= 2 (h = heat) and level t2 >=
;   level t1 (one pump: 1.5 = 1.5). Together the heat goals force
;   h2 <= -2.75. Reachable h2 cheaply: -3.25 (chill, vent) needs
;   4.25 <= h1 <= 5.25, i.e. h1 = 5, which takes 4 actions (heat, boost,
;   boost, heat); -4 (chill, vent, vent) needs 3.5 <= h1 <= 6, h1 = 4 in 3
;   actions (boost, boost, heat). Both give 2 + 4 + 1 = 3 + 3 + 1 = 7; -2.5
;   alone is infeasible (h1 >= 5 and h1 <= 4.5) and the other options cost
;   more. Verified by exhaustive search (see corpus/README.md).
(define (problem linear-p02)
  (:domain linear)
  (:objects t1 t2 - tank)
  (:init
    (= (level t1) 3)
    (= (level t2) 0)
    (= (heat t1) 0)
    (= (heat t2) 0)
    (= (step) 1))
  (:goal
    (and
      (>= (- (heat t1) (heat t2)) 7.5)
      (<= (+ (heat t1) (heat t2)) 2)
      (>= (level t2) (level t1)))))
