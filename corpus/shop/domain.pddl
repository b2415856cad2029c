; A shop open only between two timed initial literals: buying takes 4 and
; needs the shop open throughout, so the window must be long enough.
(define (domain shop)
  (:requirements :durative-actions :timed-initial-literals)
  (:predicates (open) (bought))

  (:durative-action buy
    :parameters ()
    :duration (= ?duration 4)
    :condition (over all (open))
    :effect (at end (bought))))
