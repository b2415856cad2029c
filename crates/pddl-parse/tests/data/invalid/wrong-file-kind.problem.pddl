; given as the problem, but it is a second domain
(define (domain logistics-copy)
  (:predicates (at ?x ?y)))
