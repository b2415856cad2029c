; `room` is declared twice in `:types`.
(define (domain duplicate-type)
  (:requirements :strips :typing)
  (:types robot room - object
          room - place)
  (:predicates (at ?r - robot ?x - room)))
