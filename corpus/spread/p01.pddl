; optimal-cost: 6
; 5 blocks stacked on one cell of a 3 x 3 grid, to be pairwise apart.
(define (problem p01) (:domain spread)
  (:objects b1 b2 b3 b4 b5 - block)
  (:init (= (max-x) 3) (= (max-y) 3)
    (= (x b1) 1) (= (y b1) 1) (= (x b2) 1) (= (y b2) 1) (= (x b3) 1) (= (y b3) 1) (= (x b4) 1) (= (y b4) 1) (= (x b5) 1) (= (y b5) 1))
  (:goal (and
    (or (not (= (x b1) (x b2))) (not (= (y b1) (y b2))))
    (or (not (= (x b1) (x b3))) (not (= (y b1) (y b3))))
    (or (not (= (x b1) (x b4))) (not (= (y b1) (y b4))))
    (or (not (= (x b1) (x b5))) (not (= (y b1) (y b5))))
    (or (not (= (x b2) (x b3))) (not (= (y b2) (y b3))))
    (or (not (= (x b2) (x b4))) (not (= (y b2) (y b4))))
    (or (not (= (x b2) (x b5))) (not (= (y b2) (y b5))))
    (or (not (= (x b3) (x b4))) (not (= (y b3) (y b4))))
    (or (not (= (x b3) (x b5))) (not (= (y b3) (y b5))))
    (or (not (= (x b4) (x b5))) (not (= (y b4) (y b5)))))))
