; optimal-cost: 6
; cost-model: plan length (no :metric)
; reasoning: the pen is at the office, d1 at home, d2 at the office, the case
;   at home. d1 needs put-in, move, take-out (3) and one sign at the office,
;   which files it (conditional effect); d2 needs one sign at the office; then
;   lock-office: 3 + 1 + 1 + 1 = 6. No document can be signed at home (no pen
;   there) and fetching the pen costs more.
(define (problem cond-quant-p02)
  (:domain cond-quant)
  (:objects home - location d1 d2 - document p1 - pen)
  (:init
    (case-at home)
    (at d1 home)
    (at d2 office)
    (at p1 office)
    (= (load) 0)
    (= (capacity) 10)
    (= (weight d1) 2)
    (= (weight d2) 2)
    (= (weight p1) 1))
  (:goal (and (locked) (forall (?d - document) (signed ?d)))))
