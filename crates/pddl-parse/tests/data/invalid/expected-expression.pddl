(define (domain d)
  (:functions (fuel ?t))
  (:action refuel
    :parameters (?t)
    :precondition (< (fuel ?t) :full)
    :effect (increase (fuel ?t) 10)))
