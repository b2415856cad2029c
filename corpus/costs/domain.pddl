; costs: a truck delivers packages over a road map with :action-costs.
; Driving costs the road's length (a static function), loading and unloading
; cost 1 each, and a "fly" shortcut between two airports costs a flat 10.
; Problems minimise (total-cost); their shortest plans are NOT the cheapest,
; so a planner that minimises plan length instead of cost is caught.
(define (domain costs)
  (:requirements :typing :action-costs)
  (:types location package truck)
  (:predicates
    (truck-at ?t - truck ?l - location)
    (pkg-at ?p - package ?l - location)
    (in ?p - package ?t - truck)
    (road ?from ?to - location)
    (airport ?l - location))
  (:functions (road-length ?from ?to - location) (total-cost) - number)

  (:action drive
    :parameters (?t - truck ?from ?to - location)
    :precondition (and (truck-at ?t ?from) (road ?from ?to))
    :effect (and
      (not (truck-at ?t ?from))
      (truck-at ?t ?to)
      (increase (total-cost) (road-length ?from ?to))))

  (:action fly
    :parameters (?t - truck ?from ?to - location)
    :precondition (and (truck-at ?t ?from) (airport ?from) (airport ?to))
    :effect (and
      (not (truck-at ?t ?from))
      (truck-at ?t ?to)
      (increase (total-cost) 10)))

  (:action load
    :parameters (?p - package ?t - truck ?l - location)
    :precondition (and (truck-at ?t ?l) (pkg-at ?p ?l))
    :effect (and (not (pkg-at ?p ?l)) (in ?p ?t) (increase (total-cost) 1)))

  (:action unload
    :parameters (?p - package ?t - truck ?l - location)
    :precondition (and (truck-at ?t ?l) (in ?p ?t))
    :effect (and (not (in ?p ?t)) (pkg-at ?p ?l) (increase (total-cost) 1))))
