; optimal-cost: 1
; cost-model: plan length (no :metric)
; reasoning: both counters start at 0 and the goal is c0 < c1; the goal is
;   false initially and one (increment c1) makes it true.
(define (problem counters-lite-p01)
  (:domain counters-lite)
  (:objects c0 c1 - counter)
  (:init (= (max_int) 4) (= (value c0) 0) (= (value c1) 0))
  (:goal (<= (+ (value c0) 1) (value c1))))
