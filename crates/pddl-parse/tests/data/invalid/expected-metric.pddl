(define (problem p1) (:domain d)
  (:init (= (total-cost) 0))
  (:goal (and))
  (:metric reduce (total-cost)))
