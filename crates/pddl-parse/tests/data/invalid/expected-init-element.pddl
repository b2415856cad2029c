(define (problem p1) (:domain d)
  (:objects a)
  (:init (p a) a)
  (:goal (p a)))
