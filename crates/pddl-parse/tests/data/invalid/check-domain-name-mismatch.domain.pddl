; Domain for the problem case `check-domain-name-mismatch`.
(define (domain rooms)
  (:requirements :strips :typing :numeric-fluents)
  (:types robot room)
  (:constants hall - room)
  (:predicates (at ?r - robot ?x - room) (door ?x ?y - room))
  (:functions (battery ?r - robot))
  (:action move
    :parameters (?r - robot ?from ?to - room)
    :precondition (and (at ?r ?from) (door ?from ?to) (>= (battery ?r) 1))
    :effect (and (at ?r ?to) (not (at ?r ?from)) (decrease (battery ?r) 1))))
