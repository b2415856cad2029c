; A domain with one mistake of each common kind.
(define (domain bad)
  (:requirements :strips :typing)
  (:types place)
  (:predicates (at ?p - place))
  (:action move
    :parameters (?from ?to - place)
    :precondition (and (at ?from) (att ?to))
    :effect (and (at ?to) (not (at ?from ?to)))))
