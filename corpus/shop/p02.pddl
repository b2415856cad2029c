; unsolvable: the shop is open from 5 to 8, too short for buying (4).
(define (problem open-5-8)
  (:domain shop)
  (:init (at 5 (open)) (at 8 (not (open))))
  (:goal (bought)))
