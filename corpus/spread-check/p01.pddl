; optimal-cost: 7
; 5 blocks stacked on one cell of a 3 x 3 grid: 6 moves set them apart
; (as in corpus/spread/p01), then `certify`.
(define (problem p01)
  (:domain spread-check)
  (:objects b1 b2 b3 b4 b5 - block)
  (:init
    (= (max-x) 3)
    (= (max-y) 3)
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
