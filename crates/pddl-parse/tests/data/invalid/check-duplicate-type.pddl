; `room` is declared twice in `:types`, with two supertypes: a warning, and
; `room` is a subtype of both (IPC-2006 storage writes its `area` so).
(define (domain duplicate-type)
  (:requirements :strips :typing)
  (:types robot room - object
          room - place)
  (:predicates (at ?r - robot ?x - room)))
