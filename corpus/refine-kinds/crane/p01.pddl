(define (problem lift1) (:domain crane)
 (:objects c1 - crane l1 - load)
 (:init (free c1) (= (reach c1) 6) (= (mass l1) 5) (= (capacity c1) 10) (= (max-reach c1) 12))
 (:goal (lifted l1)))
