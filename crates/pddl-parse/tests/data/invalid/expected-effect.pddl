(define (domain d)
  (:predicates (p))
  (:action a
    :parameters ()
    :effect (and (p) ?x)))
