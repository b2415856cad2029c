; `depot` is used as a constant but `:constants` only declares `home`.
(define (domain unknown-constant)
  (:requirements :strips :typing)
  (:types place)
  (:constants home - place)
  (:predicates (at ?p - place))
  (:action go-depot
    :parameters (?from - place)
    :precondition (at ?from)
    :effect (and (at depot) (not (at ?from)))))
