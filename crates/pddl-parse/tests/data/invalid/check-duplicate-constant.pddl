; `home` is declared twice in `:constants`.
(define (domain duplicate-constant)
  (:requirements :strips :typing)
  (:types place)
  (:constants home depot home - place)
  (:predicates (at ?p - place)))
