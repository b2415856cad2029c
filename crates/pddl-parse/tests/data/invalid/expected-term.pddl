(define (domain d)
  (:predicates (at ?x ?y))
  (:action a
    :parameters (?x)
    :precondition (at ?x :here)
    :effect (at ?x ?x)))
