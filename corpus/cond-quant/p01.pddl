; optimal-cost: 6
; cost-model: plan length (no :metric)
; reasoning: d1 must become filed, which needs it signed and at the office out
;   of the case: signing is 1 action, bringing d1 to the office needs put-in,
;   move, take-out (3), then filed needs either file (1) or signing at the
;   office, which needs the pen there too (put-in and take-out of the pen, 2
;   more, in place of sign at home + file); then lock-office (1). Best:
;   sign d1 home, put-in d1 home, move home office, take-out d1, file d1,
;   lock-office = 6 (the pen route costs 7).
(define (problem cond-quant-p01)
  (:domain cond-quant)
  (:objects home - location d1 - document p1 - pen)
  (:init
    (case-at home)
    (at d1 home)
    (at p1 home)
    (= (load) 0)
    (= (capacity) 10)
    (= (weight d1) 1)
    (= (weight p1) 1))
  (:goal (locked)))
