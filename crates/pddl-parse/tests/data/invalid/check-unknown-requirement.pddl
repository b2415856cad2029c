; `:numeric-fluent` is not a PDDL requirement (it is `:numeric-fluents`).
(define (domain unknown-requirement)
  (:requirements :strips :numeric-fluent)
  (:predicates (done))
  (:action finish
    :parameters ()
    :effect (done)))
