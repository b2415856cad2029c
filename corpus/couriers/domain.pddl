; Couriers drive parcels between cities (PDDL 2.1 durative actions, the
; temporally simple kind ROSPlan users write): a drive takes distance /
; speed and burns fuel at its start, loading takes 2, unloading 1 and
; refuelling depends on how empty the tank is. Two couriers can work at
; the same time, so a good schedule overlaps their actions.
(define (domain couriers)
  (:requirements
    :typing
    :durative-actions
    :numeric-fluents
    :negative-preconditions)
  (:types courier city parcel)
  (:predicates
    (at ?c - courier ?x - city)
    (parcel-at ?p - parcel ?x - city)
    (carrying ?c - courier ?p - parcel)
    (road ?x ?y - city)
    (depot ?x - city))
  (:functions
    (distance ?x ?y - city) (speed ?c - courier) (fuel ?c - courier) (capacity
      ?c - courier) (fuel-per-km ?c - courier) (deliveries))

  (:durative-action drive
    :parameters (?c - courier ?from ?to - city)
    :duration (= ?duration (/ (distance ?from ?to) (speed ?c)))
    :condition (and
      (at start (at ?c ?from))
      (at start (road ?from ?to))
      (at start (>= (fuel ?c) (* (distance ?from ?to) (fuel-per-km ?c)))))
    :effect (and
      (at start (not (at ?c ?from)))
      (at start (decrease (fuel ?c) (* (distance ?from ?to) (fuel-per-km ?c))))
      (at end (at ?c ?to))))

  (:durative-action load
    :parameters (?c - courier ?p - parcel ?x - city)
    :duration (= ?duration 2)
    :condition (and (at start (parcel-at ?p ?x)) (over all (at ?c ?x)))
    :effect (and (at start (not (parcel-at ?p ?x))) (at end (carrying ?c ?p))))

  (:durative-action unload
    :parameters (?c - courier ?p - parcel ?x - city)
    :duration (and (>= ?duration 1) (<= ?duration 3))
    :condition (and (at start (carrying ?c ?p)) (over all (at ?c ?x)))
    :effect (and
      (at start (not (carrying ?c ?p)))
      (at end (parcel-at ?p ?x))
      (at end (increase (deliveries) 1))))

  (:durative-action refuel
    :parameters (?c - courier ?x - city)
    :duration (= ?duration (/ (- (capacity ?c) (fuel ?c)) 10))
    :condition (and
      (at start (< (fuel ?c) (capacity ?c)))
      (over all (at ?c ?x))
      (over all (depot ?x)))
    :effect (at end (assign (fuel ?c) (capacity ?c)))))
