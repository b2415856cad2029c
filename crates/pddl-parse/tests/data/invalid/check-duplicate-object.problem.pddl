; `r1` is declared twice in `:objects`.
(define (problem p)
  (:domain rooms)
  (:objects r1 - robot kitchen - room r1 - robot)
  (:init (at r1 hall) (door hall kitchen) (= (battery r1) 5))
  (:goal (at r1 kitchen)))
