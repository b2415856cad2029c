; `atrobot` is a typo of the declared predicate `at-robot`.
(define (domain unknown-predicate)
  (:requirements :strips :typing)
  (:types robot room)
  (:predicates (at-robot ?r - robot ?x - room))
  (:action move
    :parameters (?r - robot ?from ?to - room)
    :precondition (atrobot ?r ?from)
    :effect (and (at-robot ?r ?to) (not (at-robot ?r ?from)))))
