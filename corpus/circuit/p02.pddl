; optimal-cost: 5
; Two lamps; the hazard touches node a and lamp2 through closed switches,
; so both must open (2 steps) and a, lamp1 and lamp2 be powered through
; s1, s2, s7 (3 steps; the detour through b and c needs 5 closes).
(define (problem p02)
  (:domain circuit)
  (:objects src a b c lamp1 lamp2 haz - node s1 s2 s3 s4 s5 s6 s7 s8 - switch)
  (:init
    (source src)
    (hazard haz)
    (wire s1 src a)
    (wire s2 a lamp1)
    (wire s3 a haz)
    (wire s4 src b)
    (wire s5 b c)
    (wire s6 c lamp2)
    (wire s7 a lamp2)
    (wire s8 haz lamp2)
    (closed s3)
    (closed s8))
  (:goal (and (powered lamp1) (powered lamp2) (safe))))
