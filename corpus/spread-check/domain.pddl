; `corpus/spread` with the pairwise-apart condition moved from the goal
; into an action's precondition, quantified: `certify` needs every two
; blocks apart. Each pair is a disjunction of four comparisons (`not =`
; is `<` or `>`), so the precondition's normal form for five blocks has
; 4^20 disjuncts: it must be planned without multiplying it out.
(define (domain spread-check)
  (:requirements
    :typing
    :numeric-fluents
    :negative-preconditions
    :disjunctive-preconditions
    :universal-preconditions
    :equality)
  (:types block)
  (:predicates (certified))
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
    :effect (and (decrease (y ?b) 1)))

  (:action certify
    :parameters ()
    :precondition (forall (?a ?b - block)
      (or (= ?a ?b) (not (= (x ?a) (x ?b))) (not (= (y ?a) (y ?b)))))
    :effect (certified)))
