(define (problem photo1) (:domain drone)
 (:objects d1 - drone)
 (:init (= (altitude d1) 50))
 (:goal (photographed d1)))
