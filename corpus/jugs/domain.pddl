; jugs: the water-jug puzzle (the "pouring water between jugs" domain the paper
; cites as the inspiration of its model). Amounts and capacities are in litres.
; PDDL 2.1 has no min(), so pouring is split in two actions with disjoint
; numeric preconditions:
;   pour-all  when everything in ?from fits into ?to (?from ends empty),
;   pour-fill when it does not (?to ends full, the rest stays in ?from).
; All right-hand sides read the state before the action, so pour-all's
; (increase (amount ?to) (amount ?from)) sees the old amount of ?from even
; though the same action assigns it 0.
; Only jugs standing at the tap can be filled or emptied (a static predicate),
; which lets a problem pose the tap-less 8-5-3 sharing puzzle.
(define (domain jugs)
  (:requirements :typing :equality :numeric-fluents)
  (:types jug)
  (:predicates (at-tap ?j - jug))
  (:functions (amount ?j - jug) (capacity ?j - jug))

  (:action fill
    :parameters (?j - jug)
    :precondition (and (at-tap ?j) (< (amount ?j) (capacity ?j)))
    :effect (and (assign (amount ?j) (capacity ?j))))

  (:action empty
    :parameters (?j - jug)
    :precondition (and (at-tap ?j) (> (amount ?j) 0))
    :effect (and (assign (amount ?j) 0)))

  (:action pour-all
    :parameters (?from ?to - jug)
    :precondition (and
      (not (= ?from ?to))
      (> (amount ?from) 0)
      (<= (+ (amount ?from) (amount ?to)) (capacity ?to)))
    :effect (and
      (increase (amount ?to) (amount ?from))
      (assign (amount ?from) 0)))

  (:action pour-fill
    :parameters (?from ?to - jug)
    :precondition (and
      (not (= ?from ?to))
      (< (amount ?to) (capacity ?to))
      (> (+ (amount ?from) (amount ?to)) (capacity ?to)))
    :effect (and
      (decrease (amount ?from) (- (capacity ?to) (amount ?to)))
      (assign (amount ?to) (capacity ?to)))))
