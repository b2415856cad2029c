; The goal names `kitchn`, which is not an object (it is `kitchen`).
(define (problem p)
  (:domain rooms)
  (:objects r1 - robot kitchen - room)
  (:init (at r1 hall) (door hall kitchen) (= (battery r1) 5))
  (:goal (at r1 kitchn)))
