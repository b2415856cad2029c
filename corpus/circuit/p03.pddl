; unsolvable
; The lamp is only reachable through the hazard node, which must stay dark.
(define (problem p03)
  (:domain circuit)
  (:objects src haz lamp - node s1 s2 - switch)
  (:init (source src) (hazard haz) (wire s1 src haz) (wire s2 haz lamp))
  (:goal (and (powered lamp) (safe))))
