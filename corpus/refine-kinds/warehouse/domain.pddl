(define (domain warehouse)
  (:requirements :strips :typing :numeric-fluents)
  (:types robot parcel)
  (:predicates (carried ?p - parcel))
  (:functions
    (payload ?r - robot) (weight ?p - parcel) (max-payload ?r - robot))

  (:action pick
    :parameters (?r - robot ?p - parcel)
    :precondition (and
      (not (carried ?p))
      (<= (+ (payload ?r) (weight ?p)) (max-payload ?r)))
    :effect (and (carried ?p) (increase (payload ?r) (weight ?p)))))
