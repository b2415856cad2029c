; The deadline of p02 a little later: open from 5 to 9.01, buying fits
; epsilon after the opening and epsilon before the closing.
(define (problem open-5-9-01)
  (:domain shop)
  (:init (at 5 (open)) (at 9.01 (not (open))))
  (:goal (bought)))
