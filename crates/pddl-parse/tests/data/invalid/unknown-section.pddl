(define (domain d)
  (:predicates (p))
  (:axioms (p)))
