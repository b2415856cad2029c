; `:requirements` is declared but lacks `:disjunctive-preconditions` for `or`.
(define (domain missing-requirement)
  (:requirements :strips)
  (:predicates (sunny) (rainy) (outside))
  (:action go-out
    :parameters ()
    :precondition (or (sunny) (rainy))
    :effect (outside)))
