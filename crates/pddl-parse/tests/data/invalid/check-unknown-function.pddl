; `(battery ?r)` is read in a precondition but never declared.
(define (domain unknown-function)
  (:requirements :typing :numeric-fluents)
  (:types robot)
  (:predicates (ready ?r - robot))
  (:functions (charge ?r - robot))
  (:action work
    :parameters (?r - robot)
    :precondition (and (ready ?r) (>= (battery ?r) 1))
    :effect (decrease (charge ?r) 1)))
