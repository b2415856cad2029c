; Two couriers with one parcel each, on separate roads: their work can
; overlap completely. c2 must refuel at the depot first.
(define (problem p02) (:domain couriers)
  (:objects c1 c2 - courier a b c d - city p1 p2 - parcel)
  (:init (at c1 a) (at c2 c) (parcel-at p1 b) (parcel-at p2 d) (depot c)
    (road a b) (road b a) (road c d) (road d c)
    (= (distance a b) 10) (= (distance b a) 10) (= (distance c d) 30) (= (distance d c) 30)
    (= (speed c1) 5) (= (speed c2) 10)
    (= (fuel c1) 100) (= (capacity c1) 100) (= (fuel-per-km c1) 1)
    (= (fuel c2) 20) (= (capacity c2) 80) (= (fuel-per-km c2) 1)
    (= (deliveries) 0))
  (:goal (and (parcel-at p1 a) (parcel-at p2 c) (>= (deliveries) 2)))
  (:metric minimize (total-time)))
