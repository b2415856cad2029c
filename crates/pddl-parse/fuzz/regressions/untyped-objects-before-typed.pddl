; optimal-cost: 3
; cost-model: plan length (no :metric)
; reasoning: from (0, drive b c, unload p1,
;   load p2, drive c b, drive b a, unload p2 (8 actions). The shortest plan
;   (6 actions, the direct roads) costs 12.
(define (problem costs-p03)
  (:domain costs)
  (:objects
    a bunters-lite)
  (:objects c0 c1 c2 - counter)
  (:init
    (= (max_int) 4)
    (= (value c0) 0)
    (= (value c1) 0)
    (= (value c2) 0))
  (:goal (and
    (<= (+ (value c0) 1) (value c1))
    (<= (+ (value c1) 1) (value c2)))))
