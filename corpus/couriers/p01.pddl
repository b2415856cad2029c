; One courier, one parcel, one road: drive (10 / 5 = 2), load (2), drive
; back (2), unload (1).
(define (problem p01)
  (:domain couriers)
  (:objects c1 - courier a b - city p1 - parcel)
  (:init
    (at c1 a)
    (parcel-at p1 b)
    (road a b)
    (road b a)
    (= (distance a b) 10)
    (= (distance b a) 10)
    (= (speed c1) 5)
    (= (fuel c1) 100)
    (= (capacity c1) 100)
    (= (fuel-per-km c1) 1)
    (= (deliveries) 0))
  (:goal (parcel-at p1 a))
  (:metric minimize total-time))
