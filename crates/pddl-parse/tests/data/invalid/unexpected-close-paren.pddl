(define (domain extra-paren)
  (:predicates (p)))
  )
