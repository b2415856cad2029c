; A problem that never says which domain it belongs to.
(define (problem lost)
  (:objects a b)
  (:init (p a))
  (:goal (p b)))
