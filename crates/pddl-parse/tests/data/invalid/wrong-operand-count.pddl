(define (domain d)
  (:functions (fuel ?t) (cap ?t))
  (:action refuel
    :parameters (?t)
    :precondition (< (fuel ?t) (/ (cap ?t)))
    :effect (assign (fuel ?t) (cap ?t))))
