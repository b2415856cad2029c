; optimal-cost: 10
; Never enter r2: out and back the long way (4 + 4 moves, pick, drop);
; without the constraint 8.
(define (problem p01)
  (:domain patrol)
  (:objects r1 r2 r3 r4 r5 r6 - room)
  (:init
    (at r1)
    (parcel-at r5)
    (adj r1 r2)
    (adj r2 r1)
    (adj r2 r3)
    (adj r3 r2)
    (adj r3 r5)
    (adj r5 r3)
    (adj r1 r4)
    (adj r4 r1)
    (adj r4 r6)
    (adj r6 r4)
    (adj r6 r3)
    (adj r3 r6))
  (:goal (parcel-at r1))
  (:constraints (always (not (at r2)))))
