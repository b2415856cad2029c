; `at` is declared twice in `:predicates`, once per spelling.
(define (domain duplicate-predicate)
  (:requirements :strips :typing)
  (:types robot room)
  (:predicates (at ?r - robot ?x - room)
               (AT ?r - robot)))
