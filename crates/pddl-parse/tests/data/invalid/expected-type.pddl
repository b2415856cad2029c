(define (domain d)
  (:types truck - )
  (:predicates (p)))
