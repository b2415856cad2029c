; `rover -object` lacks the space after `-`, so `-object` reads as a type name.
(define (domain dashed-type-name)
  (:requirements :strips :typing)
  (:types rover -object waypoint -object)
  (:predicates (at ?r - rover ?w - waypoint)))
