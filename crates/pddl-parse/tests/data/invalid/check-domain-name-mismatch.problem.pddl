; The problem names domain `room`, but the domain is `rooms`.
(define (problem p)
  (:domain room)
  (:objects r1 - robot kitchen - room)
  (:init (at r1 hall) (door hall kitchen) (= (battery r1) 5))
  (:goal (at r1 kitchen)))
