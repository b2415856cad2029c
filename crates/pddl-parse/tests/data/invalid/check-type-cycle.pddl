; `vehicle` and `truck` are each declared as a subtype of the other.
(define (domain type-cycle)
  (:requirements :strips :typing)
  (:types truck - vehicle
          vehicle - truck
          place)
  (:predicates (at ?v - vehicle ?p - place)))
