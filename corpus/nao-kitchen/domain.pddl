; NAO kitchen case study: the "grip a cup" task of section 4 of
; "Experience-based Refinement of Task Planning Knowledge in Autonomous Robots"
; (Figure 9), written from the paper's description.
;
; Units: distances in centimetres, angles in degrees.
; The robot first walks to a waypoint in front of the table (goto), then grips
; the cup with its right hand (grip). Whether the grip can succeed depends on
; two sensed attributes the KB holds as numeric fluents:
;   X1 = (dist_to ?waypoint1 ?waypoint2): distance from the robot's waypoint to
;        the waypoint of the cup on the table;
;   X2 = (hwangle ?r): the HeadYaw angle at which the robot sees the cup.
; The KB's bounds (mindis/maxdis per gripper, minhwangle/maxhwangle per robot)
; are set in the problem's init; those are the values ADKRA refines.
; Ground truth observed on the real robot, right hand: distance 15..23 cm and
; angle -25..0 deg, with the angle range narrowing as the distance grows
; (about -12..0 deg at 20 cm). This domain, like the paper's, ignores that
; relationship (the "collective" fault of section 5.5); see
; faults/truth-domain.pddl for a model that has it.
(define (domain NAO)
  (:requirements :strips :typing :numeric-fluents)
  (:types waypoint thing robot gripper)
  (:predicates
    (atrobby ?r - robot ?x - waypoint) ; the robot stands at waypoint ?x
    (pos ?o - thing ?x - waypoint) ; object ?o is placed at waypoint ?x
    (free ?r - robot ?g - gripper) ; gripper ?g of ?r holds nothing
    (carry ?r - robot ?o - thing ?g - gripper)) ; ?r holds ?o in gripper ?g
  (:functions
    ; sensed distance (cm) between two waypoints; static in the model
    (dist_to ?x1 ?x2 - waypoint)
    ; KB bounds of the distance rule "dis" for a gripper (cm)
    (maxdis ?grp - gripper) (mindis ?grp - gripper)
    ; sensed HeadYaw angle (deg) to the target cup; static in the model
    (hwangle ?r - robot)
    ; KB bounds of the "HeadYawAngle" rule (deg)
    (maxhwangle ?r - robot) (minhwangle ?r - robot))

  ; Walking has no numeric precondition: any waypoint can be reached. Its
  ; choice of ?to is what the distance rule of grip constrains, so a wrong
  ; bound surfaces as a plan whose goto leads to a bad grip position.
  (:action goto
    :parameters (?r - robot ?from ?to - waypoint)
    :precondition (and (atrobby ?r ?from))
    :effect (and (atrobby ?r ?to) (not (atrobby ?r ?from))))

  ; Gripping ?obj, standing at ?waypoint1, the cup at ?waypoint2. The four
  ; numeric conditions are the paper's plan rules: strict comparisons, as in
  ; Figure 9 and in the paper's notation (23cm > dis > 15cm,
  ; 0.0 > HeadYawAngle > -25).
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
      ; distance rule "dis"
      (> (dist_to ?waypoint1 ?waypoint2) (mindis ?g))
      (< (dist_to ?waypoint1 ?waypoint2) (maxdis ?g))
      ; HeadYawAngle rule
      (< (hwangle ?r) (maxhwangle ?r))
      (> (hwangle ?r) (minhwangle ?r)))
    :effect (and (carry ?r ?obj ?g) (not (free ?r ?g)))))
