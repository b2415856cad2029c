; ROSPlan's problem generator writes its metric as a one-operand sum.
(define (problem p1) (:domain d)
  (:init (= (driven) 0) (= (walked) 0))
  (:goal (and))
  (:metric minimize (+ (+ (* 1 (driven)) (* 3 (walked))))))
