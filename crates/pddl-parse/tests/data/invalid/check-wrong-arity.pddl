; `at` takes two arguments but the effect gives it one.
(define (domain wrong-arity)
  (:requirements :strips :typing)
  (:types robot room)
  (:predicates (at ?r - robot ?x - room))
  (:action move
    :parameters (?r - robot ?from ?to - room)
    :precondition (at ?r ?from)
    :effect (and (at ?to) (not (at ?r ?from)))))
