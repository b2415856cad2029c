; The arguments of `at` are swapped: a room where a robot is expected.
(define (domain wrong-argument-type)
  (:requirements :strips :typing)
  (:types robot room)
  (:predicates (at ?r - robot ?x - room))
  (:action move
    :parameters (?r - robot ?from ?to - room)
    :precondition (at ?r ?from)
    :effect (and (at ?to ?r) (not (at ?r ?from)))))
