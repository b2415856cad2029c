(define (domain d)
  (:predicates (p) (q))
  (:action a
    :parameters ()
    :effect (p)
    :effect (q)))
