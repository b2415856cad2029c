(define (domain d)
  (:predicates (p))
  (:init (p)))
