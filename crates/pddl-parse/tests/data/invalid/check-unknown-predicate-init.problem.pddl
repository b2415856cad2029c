; `(open hall)` uses a predicate the domain does not declare.
(define (problem p)
  (:domain rooms)
  (:objects r1 - robot kitchen - room)
  (:init (at r1 hall) (door hall kitchen) (open hall) (= (battery r1) 5))
  (:goal (at r1 kitchen)))
