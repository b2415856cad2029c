; `(at kitchen r1)` swaps a room and a robot in the initial state.
(define (problem p)
  (:domain rooms)
  (:objects r1 - robot kitchen - room)
  (:init (at kitchen r1) (door hall kitchen) (= (battery r1) 5))
  (:goal (at r1 kitchen)))
