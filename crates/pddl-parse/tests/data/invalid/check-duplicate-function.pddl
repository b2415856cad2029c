; `charge` is declared twice in `:functions`.
(define (domain duplicate-function)
  (:requirements :typing :numeric-fluents)
  (:types robot)
  (:functions (charge ?r - robot)
              (capacity ?r - robot)
              (charge ?r - robot)))
