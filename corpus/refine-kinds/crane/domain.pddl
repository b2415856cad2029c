(define (domain crane)
  (:requirements :strips :typing :numeric-fluents)
  (:types crane load)
  (:predicates (lifted ?l - load) (free ?c - crane))
  (:functions
    (reach ?c - crane) (mass ?l - load) (capacity ?c - crane) (max-reach
      ?c - crane))

  (:action lift
    :parameters (?c - crane ?l - load)
    :precondition (and
      (free ?c)
      (<= (reach ?c) (max-reach ?c))
      (<= (mass ?l) (capacity ?c)))
    :effect (and (lifted ?l))))
