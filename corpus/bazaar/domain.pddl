; A trader grows its cash by buying goods where they are cheap and selling
; them where they are dear. Buying spends what selling earns, and the cart
; holds only so much: the way to the goal is a cycle of purchases, trips
; and sales, which a relaxation that ignores spending does not see.
(define (domain bazaar)
  (:requirements :typing :numeric-fluents)
  (:types market good)
  (:predicates (at ?m - market) (road ?from ?to - market))
  (:functions
    (cash) (room) (carried ?g - good) (price ?g - good ?m - market) (toll
      ?from ?to - market))

  (:action travel
    :parameters (?from ?to - market)
    :precondition (and (at ?from) (road ?from ?to) (>= (cash) (toll ?from ?to)))
    :effect (and (not (at ?from)) (at ?to) (decrease (cash) (toll ?from ?to))))

  (:action buy
    :parameters (?g - good ?m - market)
    :precondition (and (at ?m) (>= (room) 1) (>= (cash) (price ?g ?m)))
    :effect (and
      (decrease (room) 1)
      (increase (carried ?g) 1)
      (decrease (cash) (price ?g ?m))))

  (:action sell
    :parameters (?g - good ?m - market)
    :precondition (and (at ?m) (>= (carried ?g) 1))
    :effect (and
      (increase (room) 1)
      (decrease (carried ?g) 1)
      (increase (cash) (price ?g ?m)))))
