(define (domain stray)
  (:predicates (p ?x) [q]))
