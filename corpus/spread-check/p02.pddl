; unsolvable
; Five blocks cannot be pairwise apart on a 2 x 2 grid.
(define (problem p02)
  (:domain spread-check)
  (:objects b1 b2 b3 b4 b5 - block)
  (:init
    (= (max-x) 2)
    (= (max-y) 2)
    (= (x b1) 1)
    (= (y b1) 1)
    (= (x b2) 1)
    (= (y b2) 1)
    (= (x b3) 1)
    (= (y b3) 1)
    (= (x b4) 1)
    (= (y b4) 1)
    (= (x b5) 1)
    (= (y b5) 1))
  (:goal (certified)))
