(define (domain logistics)
  (:predicates (at ?x ?y)))
