; The NAO kitchen domain as the real robot behaves (the "hidden truth" a
; simulator or true-model backend can use to decide whether a grip succeeds).
; Same names as ../domain.pddl, plus one function the paper's KB lacks:
;   (hwangle_narrowing ?g): how many degrees the lower angle bound moves
;   towards 0 per centimetre of distance beyond mindis.
; The paper (section 5.5, Figures 16-17) reports for the right hand that 15 cm
; accepts the full range 0 > angle > -25 and 20 cm only about 0 > angle > -12:
; (-12 - -25) / (20 - 15) = 2.6 deg/cm. The grip condition becomes
;   hwangle > minhwangle + hwangle_narrowing * (dist_to - mindis)
; which at 23 cm leaves about 0 > angle > -4.2. With hwangle_narrowing 0 the
; model reduces to ../domain.pddl, the independent ranges the paper uses as the
; truth in its distance, angle and group experiments; the collective
; experiment's truth has the narrowing (2.6).
(define (domain NAO)
  (:requirements :strips :typing :numeric-fluents)
  (:types waypoint thing robot gripper)
  (:predicates
    (atrobby ?r - robot ?x - waypoint)
    (pos ?o - thing ?x - waypoint)
    (free ?r - robot ?g - gripper)
    (carry ?r - robot ?o - thing ?g - gripper))
  (:functions
    (dist_to ?x1 ?x2 - waypoint) (maxdis ?grp - gripper) (mindis ?grp - gripper) (hwangle
      ?r - robot) (maxhwangle ?r - robot) (minhwangle ?r - robot)
    ; degrees per centimetre; the attribute relationship (angle is the
    ; "slave" of distance in the paper's Figure 13)
    (hwangle_narrowing ?grp - gripper))

  (:action goto
    :parameters (?r - robot ?from ?to - waypoint)
    :precondition (and (atrobby ?r ?from))
    :effect (and (atrobby ?r ?to) (not (atrobby ?r ?from))))

  (:action grip
    :parameters (
      ?r - robot
      ?obj - thing
      ?waypoint1 ?waypoint2 - waypoint
      ?g - gripper)
    :precondition (and
      (atrobby ?r ?waypoint1)
      (pos ?obj ?waypoint2)
      (free ?r ?g)
      (> (dist_to ?waypoint1 ?waypoint2) (mindis ?g))
      (< (dist_to ?waypoint1 ?waypoint2) (maxdis ?g))
      (< (hwangle ?r) (maxhwangle ?r))
      ; the lower angle bound rises linearly with the distance
      (>
        (hwangle ?r)
        (+
          (minhwangle ?r)
          (*
            (hwangle_narrowing ?g)
            (- (dist_to ?waypoint1 ?waypoint2) (mindis ?g))))))
    :effect (and (carry ?r ?obj ?g) (not (free ?r ?g)))))
