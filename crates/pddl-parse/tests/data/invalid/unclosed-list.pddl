; the action is never closed
(define (domain unclosed)
  (:predicates (p))
  (:action a
    :parameters ()
    :effect (p))
