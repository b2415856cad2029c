(define (problem pick1) (:domain warehouse)
 (:objects r1 - robot p1 - parcel)
 (:init (= (payload r1) 10) (= (weight p1) 5) (= (max-payload r1) 50))
 (:goal (carried p1)))
