(define (:domain header-as-section)
  (:predicates (p)))
