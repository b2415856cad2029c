(define (domain d)
  (:requirements :strips typing)
  (:predicates (p)))
