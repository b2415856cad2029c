; Two actions are both named `move`.
(define (domain duplicate-action)
  (:requirements :strips)
  (:predicates (here) (there))
  (:action move
    :parameters ()
    :precondition (here)
    :effect (and (there) (not (here))))
  (:action move
    :parameters ()
    :precondition (there)
    :effect (and (here) (not (there)))))
