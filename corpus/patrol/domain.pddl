; A robot fetches a parcel through a small building; the problems add
; PDDL 3 state-trajectory constraints, several per `:constraints` as
; unified-planning writes them. Rooms: r1 - r2 - r3 - r5, and the longer
; way r1 - r4 - r6 - r3.
(define (domain patrol)
  (:requirements :strips :typing :negative-preconditions :constraints)
  (:types room)
  (:predicates
    (at ?r - room)
    (adj ?a ?b - room)
    (carrying)
    (parcel-at ?r - room))

  (:action move
    :parameters (?a ?b - room)
    :precondition (and (at ?a) (adj ?a ?b))
    :effect (and (not (at ?a)) (at ?b)))

  (:action pick
    :parameters (?r - room)
    :precondition (and (at ?r) (parcel-at ?r) (not (carrying)))
    :effect (and (carrying) (not (parcel-at ?r))))

  (:action drop
    :parameters (?r - room)
    :precondition (and (at ?r) (carrying))
    :effect (and (not (carrying)) (parcel-at ?r))))
