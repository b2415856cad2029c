; `?too` is not a parameter of `move` (it is `?to`).
(define (domain undeclared-parameter)
  (:requirements :strips :typing)
  (:types robot room)
  (:predicates (at ?r - robot ?x - room))
  (:action move
    :parameters (?r - robot ?from ?to - room)
    :precondition (at ?r ?from)
    :effect (and (at ?r ?too) (not (at ?r ?from)))))
