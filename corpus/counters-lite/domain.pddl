; counters-lite: a small version of the IPC-2018 numeric "counters" domain.
; Each counter holds an integer in [0, max_int]; one action changes one
; counter by one. Goals are chains of strict orderings written as
; (<= (+ (value ?c1) 1) (value ?c2)), the IPC spelling of value c1 < value c2.
; The optimal plan length is the minimum total distance (sum of |new - old|)
; to an assignment that satisfies the chain within the bounds.
(define (domain counters-lite)
  (:requirements :typing :numeric-fluents)
  (:types counter)
  (:functions (value ?c - counter) (max_int))

  (:action increment
    :parameters (?c - counter)
    :precondition (<= (+ (value ?c) 1) (max_int))
    :effect (and (increase (value ?c) 1)))

  (:action decrement
    :parameters (?c - counter)
    :precondition (>= (value ?c) 1)
    :effect (and (decrease (value ?c) 1))))
