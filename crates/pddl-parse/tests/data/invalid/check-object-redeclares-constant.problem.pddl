; `hall` is already a constant of the domain (a warning).
(define (problem p)
  (:domain rooms)
  (:objects r1 - robot hall kitchen - room)
  (:init (at r1 hall) (door hall kitchen) (= (battery r1) 5))
  (:goal (at r1 kitchen)))
