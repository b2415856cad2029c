(define (problem p1) (:domain d)
  (:init (p))
  (:constraints (within soon (p))))
