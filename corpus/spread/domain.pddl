; Blocks on a grid that must end up pairwise apart: each goal conjunct is a
; disjunction (`x` differs or `y` differs), as IPC-2023's block-grouping
; writes them. Multiplied out, the goal of p02 would have 4^15 disjuncts.
(define (domain spread)
  (:requirements
    :typing
    :numeric-fluents
    :negative-preconditions
    :disjunctive-preconditions)
  (:types block)
  (:functions (x ?b - block) (y ?b - block) (max-x) (max-y))

  (:action right
    :parameters (?b - block)
    :precondition (< (x ?b) (max-x))
    :effect (and (increase (x ?b) 1)))

  (:action left
    :parameters (?b - block)
    :precondition (> (x ?b) 1)
    :effect (and (decrease (x ?b) 1)))

  (:action up
    :parameters (?b - block)
    :precondition (< (y ?b) (max-y))
    :effect (and (increase (y ?b) 1)))

  (:action down
    :parameters (?b - block)
    :precondition (> (y ?b) 1)
    :effect (and (decrease (y ?b) 1))))
