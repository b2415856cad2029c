(define (domain d)
  (:functions (fuel ?t))
  (:action refuel
    :parameters (?t)
    :effect (increase 10 (fuel ?t))))
