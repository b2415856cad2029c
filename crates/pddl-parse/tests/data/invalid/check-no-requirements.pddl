; No `:requirements` section, but typing and numeric fluents are used.
(define (domain no-requirements)
  (:types counter)
  (:functions (value ?c - counter))
  (:action increment
    :parameters (?c - counter)
    :effect (increase (value ?c) 1)))
