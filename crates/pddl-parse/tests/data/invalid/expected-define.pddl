(domain missing-define
  (:predicates (p)))
