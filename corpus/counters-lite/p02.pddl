; optimal-cost: 3
; cost-model: plan length (no :metric)
; reasoning: from (0, 0, 0) the chain c0 < c1 < c2 needs c1 >= 1 and c2 >= 2
;   (c0 cannot go below 0), so at least 1 + 2 = 3 increments; (0, 1, 2)
;   reaches it with exactly 3.
(define (problem counters-lite-p02)
  (:domain counters-lite)
  (:objects c0 c1 c2 - counter)
  (:init (= (max_int) 4) (= (value c0) 0) (= (value c1) 0) (= (value c2) 0))
  (:goal
    (and (<= (+ (value c0) 1) (value c1)) (<= (+ (value c1) 1) (value c2)))))
