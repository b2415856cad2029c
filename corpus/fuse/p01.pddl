; needs-concurrency
(define (problem p01)
  (:domain fuse)
  (:objects m1 - match f1 - fuse)
  (:init (unused m1) (handfree))
  (:goal (mended f1)))
