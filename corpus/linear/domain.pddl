; linear: two tanks with a liquid level and a (signed) heat value, and a
; heater whose step can be doubled. It exercises linear numeric conditions
; over several fluents, increase/decrease by constants and by fluents,
; scale-up, assign, decimal constants and negative numbers. All constants are
; dyadic fractions (1.5, 0.75, -2.5), exact in binary floating point, so no
; comparison depends on a tolerance.
(define (domain linear)
  (:requirements :typing :equality :numeric-fluents)
  (:types tank)
  (:functions (level ?t - tank) (heat ?t - tank) (step))

  ; move 1.5 units of liquid between two different tanks
  (:action pump
    :parameters (?from ?to - tank)
    :precondition (and (not (= ?from ?to)) (>= (level ?from) 1.5))
    :effect (and (decrease (level ?from) 1.5) (increase (level ?to) 1.5)))

  ; heat by the current step (an increase by a fluent)
  (:action warm
    :parameters (?t - tank)
    :precondition (<= (heat ?t) 10)
    :effect (and (increase (heat ?t) (step))))

  ; double the heater step while it is below 4
  (:action boost
    :parameters ()
    :precondition (< (step) 4)
    :effect (and (scale-up (step) 2)))

  ; set a tank's heat to a fixed negative value
  (:action chill
    :parameters (?t - tank)
    :precondition (> (heat ?t) -2.5)
    :effect (and (assign (heat ?t) -2.5)))

  ; lower the heat a little, down to a floor
  (:action vent
    :parameters (?t - tank)
    :precondition (> (heat ?t) -5)
    :effect (and (decrease (heat ?t) 0.75))))
