(define (domain d)
  (:predicates (p))
  (:action a
    :parameters ()
    :preconditions (p)
    :effect (p)))
