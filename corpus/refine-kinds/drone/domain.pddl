(define (domain drone)
  (:requirements :strips :typing :numeric-fluents)
  (:types drone)
  (:predicates (photographed ?d - drone))
  (:functions (altitude ?d - drone))

  (:action photograph
    :parameters (?d - drone)
    :precondition (and (<= (altitude ?d) 120))
    :effect (and (photographed ?d))))
