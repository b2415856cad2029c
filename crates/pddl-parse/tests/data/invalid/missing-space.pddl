; `(aircraft?a)`, as IPC-2002 zenotravel writes it: read as `(aircraft ?a)`
; with a warning, also between two variables.
(define (domain missing-space)
  (:requirements :strips)
  (:predicates (aircraft ?a) (link ?a ?b))
  (:action fly
    :parameters (?a ?b)
    :precondition (and (aircraft?a) (link ?a?b))
    :effect (link ?b ?a)))
