; optimal-cost: 3
; The lamp hangs off node a, and so does the hazard, through a closed
; switch: close s1 and s2 and open s3. Closing s1 while s3 is closed
; powers the hazard, after which nothing can be closed until s3 opens.
(define (problem p01)
  (:domain circuit)
  (:objects src a lamp haz - node s1 s2 s3 - switch)
  (:init
    (source src)
    (hazard haz)
    (wire s1 src a)
    (wire s2 a lamp)
    (wire s3 a haz)
    (closed s3))
  (:goal (and (powered lamp) (safe))))
