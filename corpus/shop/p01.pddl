; The shop opens at 5 and closes at 12: buying fits inside.
(define (problem open-5-12)
  (:domain shop)
  (:init (at 5 (open)) (at 12 (not (open))))
  (:goal (bought)))
