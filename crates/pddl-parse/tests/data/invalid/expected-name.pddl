(define (domain d)
  (:predicates (p))
  (:action ?move
    :parameters ()
    :effect (p)))
