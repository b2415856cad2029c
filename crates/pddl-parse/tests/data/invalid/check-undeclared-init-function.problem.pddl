; `:init` assigns `distance`, which the domain never declares (a warning:
; benchmark problems do this and must still be accepted).
(define (problem p)
  (:domain rooms)
  (:objects r1 - robot kitchen - room)
  (:init (at r1 hall) (door hall kitchen) (= (battery r1) 5)
         (= (distance hall kitchen) 3)
         (= (distance kitchen hall) 3))
  (:goal (at r1 kitchen)))
