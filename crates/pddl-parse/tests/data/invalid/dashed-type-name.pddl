; `rover -object` lacks the space after `-`: read as `rover - object`, with
; a warning at each such type, in every kind of typed list.
(define (domain dashed-type-name)
  (:requirements :strips :typing :numeric-fluents)
  (:types rover -object waypoint -object)
  (:constants base -waypoint)
  (:predicates (at ?r -rover ?w - waypoint))
  (:functions (charge ?r -rover) -number)
  (:action go
    :parameters (?r -rover ?to -waypoint)
    :effect (at ?r ?to)))
