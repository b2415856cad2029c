; The effect increases `energy`, which `:functions` never declares.
(define (domain undeclared-fluent)
  (:requirements :typing :numeric-fluents)
  (:types robot)
  (:predicates (idle ?r - robot))
  (:functions (charge ?r - robot))
  (:action rest
    :parameters (?r - robot)
    :precondition (idle ?r)
    :effect (increase (energy ?r) 1)))
