; `?x` is listed twice in the parameters of `swap`.
(define (domain duplicate-parameter)
  (:requirements :strips)
  (:predicates (link ?a ?b))
  (:action swap
    :parameters (?x ?y ?x)
    :precondition (link ?x ?y)
    :effect (and (link ?y ?x) (not (link ?x ?y)))))
