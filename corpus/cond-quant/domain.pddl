; cond-quant: an ADL briefcase world with a numeric load limit. It exercises
; conditional effects (when), universal effects (forall), universal and
; existential preconditions, negative preconditions, equality, an `either`
; parameter type, a domain constant and a quantified goal.
;
; The case moves between locations and takes along everything inside it
; (forall + when). Documents must be signed, which needs a pen lying (not in
; the case) where the document is; signing at the constant `office` files the
; document at once (when + equality), elsewhere it must be filed later at the
; office. The office can be locked once every document is filed.
(define (domain cond-quant)
  (:requirements
    :typing
    :negative-preconditions
    :equality
    :universal-preconditions
    :existential-preconditions
    :conditional-effects
    :numeric-fluents)
  (:types location item - object document pen - item)
  (:constants office - location)
  (:predicates
    (case-at ?l - location)
    (at ?x - item ?l - location)
    (in ?x - item)
    (signed ?d - document)
    (filed ?d - document)
    (locked))
  (:functions (load) (capacity) (weight ?x - item))

  (:action move
    :parameters (?from ?to - location)
    :precondition (and (case-at ?from) (not (= ?from ?to)))
    :effect (and
      (not (case-at ?from))
      (case-at ?to)
      (forall (?x - item) (when (in ?x) (and (at ?x ?to) (not (at ?x ?from)))))))

  ; (either document pen) is the same set as item; the spelling is the point.
  (:action put-in
    :parameters (?x - (either document pen) ?l - location)
    :precondition (and
      (case-at ?l)
      (at ?x ?l)
      (not (in ?x))
      (<= (+ (load) (weight ?x)) (capacity)))
    :effect (and (in ?x) (increase (load) (weight ?x))))

  (:action take-out
    :parameters (?x - item)
    :precondition (in ?x)
    :effect (and (not (in ?x)) (decrease (load) (weight ?x))))

  (:action sign
    :parameters (?d - document ?l - location)
    :precondition (and
      (at ?d ?l)
      (not (in ?d))
      (not (signed ?d))
      (exists (?p - pen) (and (at ?p ?l) (not (in ?p)))))
    :effect (and (signed ?d) (when (= ?l office) (filed ?d))))

  (:action file
    :parameters (?d - document)
    :precondition (and
      (at ?d office)
      (not (in ?d))
      (signed ?d)
      (not (filed ?d)))
    :effect (filed ?d))

  (:action lock-office
    :parameters ()
    :precondition (and
      (case-at office)
      (not (locked))
      (forall (?d - document) (filed ?d)))
    :effect (locked)))
