; optimal-cost: 2
; cost-model: plan length (no :metric)
; reasoning: the robot must move next to the table (goto) and then grip (grip);
;   it starts at wp0 (60 cm away, outside any bound), so no 1-step plan exists.
;   With the faulty maxdis 27 both wp2 (25 cm) and wp4 (20 cm) satisfy the
;   distance rule, so a planner may return the paper's Figure 11 plan
;   (goto nao wp0 wp2) (grip nao redcup wp2 wp1 grp), which fails on the robot
;   because the true bound is 23 cm.
; The paper's case study (Figures 9-11) with the faulty KB: maxdis 27 instead
; of the true 23. Refining (= (maxdis grp) 27) to 23 gives p02.
(define (problem nao-kitchen-p01)
  (:domain NAO)
  (:objects
    nao - robot
    grp - gripper
    redcup - thing
    wp0 wp1 wp2 wp3 wp4 - waypoint)
  (:init
    (atrobby nao wp0)
    (pos redcup wp1)
    (free nao grp)
    ; distances (cm) from each waypoint to the cup's place wp1 on the table
    (= (dist_to wp0 wp1) 60)
    (= (dist_to wp1 wp1) 0)
    (= (dist_to wp2 wp1) 25)
    (= (dist_to wp3 wp1) 31)
    (= (dist_to wp4 wp1) 20)
    ; distance rule bounds of the right hand (faulty maxdis)
    (= (mindis grp) 15)
    (= (maxdis grp) 27)
    ; HeadYaw angle (deg) to the cup and the angle rule bounds
    (= (hwangle nao) -10)
    (= (minhwangle nao) -25)
    (= (maxhwangle nao) 0))
  (:goal (carry nao redcup grp)))
