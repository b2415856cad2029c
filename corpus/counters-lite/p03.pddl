; optimal-cost: 8
; cost-model: plan length (no :metric)
; reasoning: start (3, 2, 1, 0), goal c0 < c1 < c2 < c3 within [0, 5]. The
;   cost of a target (v0..v3) is sum |vi - initial_i|. Pair c0 with c3:
;   v3 - v0 >= 3 while initially c3 - c0 = -3, so |v0 - 3| + |v3 - 0| >= 6;
;   pair c1 with c2: v2 - v1 >= 1 while initially c2 - c1 = -1, so
;   |v1 - 2| + |v2 - 1| >= 2. Hence cost >= 8, and (1, 2, 3, 4) costs
;   2 + 0 + 2 + 4 = 8.
(define (problem counters-lite-p03)
  (:domain counters-lite)
  (:objects c0 c1 c2 c3 - counter)
  (:init
    (= (max_int) 5)
    (= (value c0) 3)
    (= (value c1) 2)
    (= (value c2) 1)
    (= (value c3) 0))
  (:goal
    (and
      (<= (+ (value c0) 1) (value c1))
      (<= (+ (value c1) 1) (value c2))
      (<= (+ (value c2) 1) (value c3)))))
