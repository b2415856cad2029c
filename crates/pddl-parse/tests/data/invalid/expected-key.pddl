(define (domain d)
  (:predicates (p))
  (:action a
    (?x)
    :effect (p)))
