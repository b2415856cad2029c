; Switches between nodes of a circuit. Whether a node is powered is not
; stored but derived (PDDL 2.2 axioms): recursively through closed
; switches, with a negated derived predicate one stratum up (`dark`) and a
; universal one above that (`safe`). A switch may only be closed while no
; hazard node is powered; opening is always allowed.
(define (domain circuit)
  (:requirements
    :typing
    :negative-preconditions
    :disjunctive-preconditions
    :existential-preconditions
    :universal-preconditions
    :derived-predicates)
  (:types node switch)
  (:predicates
    (wire ?s - switch ?a ?b - node)
    (closed ?s - switch)
    (source ?n - node)
    (hazard ?n - node)
    (powered ?n - node)
    (dark ?n - node)
    (safe))

  (:derived (powered ?n - node)
    (or
      (source ?n)
      (exists (?s - switch ?m - node)
        (and (closed ?s) (or (wire ?s ?m ?n) (wire ?s ?n ?m)) (powered ?m)))))

  (:derived (dark ?n - node) (not (powered ?n)))

  (:derived (safe) (forall (?n - node) (or (not (hazard ?n)) (dark ?n))))

  (:action close
    :parameters (?s - switch)
    :precondition (and (not (closed ?s)) (safe))
    :effect (closed ?s))

  (:action open
    :parameters (?s - switch)
    :precondition (closed ?s)
    :effect (not (closed ?s))))
