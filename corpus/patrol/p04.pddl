; optimal-cost: 12
; Every state in which the robot carries the parcel must be followed by
; a visit to r6, the last one (at r1, just before the drop) included: so
; after the drop the robot walks r1 - r4 - r6 and back, since it must end
; at home (8 + 4). Each room holds the parcel at most once, and r4 is
; visited on the way.
(define (problem p04)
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
  (:constraints
    (and
      (sometime-after (carrying) (at r6))
      (forall (?r - room) (at-most-once (parcel-at ?r)))
      (sometime (at r4))
      (at end (at r1)))))
