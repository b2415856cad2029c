(define (domain twice)
  (:predicates (p)))
(define (domain again)
  (:predicates (q)))
