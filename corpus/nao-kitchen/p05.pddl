; optimal-cost: 2
; cost-model: plan length (no :metric)
; reasoning: of the seven candidate waypoints only wp5 (16 cm) lies within
;   15 < dist < 23 of the cup at wp1, and the angle -20 deg is inside
;   -25 < angle < 0; the plan is (goto nao wp7 wp5) (grip nao redcup wp5 wp1 grp).
; A larger kitchen: the robot starts at wp7 and must pick the one good spot.
(define (problem nao-kitchen-p05)
  (:domain NAO)
  (:objects
    nao - robot
    grp - gripper
    redcup - thing
    wp0 wp1 wp2 wp3 wp4 wp5 wp6 wp7 - waypoint)
  (:init
    (atrobby nao wp7)
    (pos redcup wp1)
    (free nao grp)
    (= (dist_to wp0 wp1) 35)
    (= (dist_to wp1 wp1) 0)
    (= (dist_to wp2 wp1) 24)
    (= (dist_to wp3 wp1) 26)
    (= (dist_to wp4 wp1) 14)
    (= (dist_to wp5 wp1) 16)
    (= (dist_to wp6 wp1) 30)
    (= (dist_to wp7 wp1) 120)
    (= (mindis grp) 15)
    (= (maxdis grp) 23)
    (= (hwangle nao) -20)
    (= (minhwangle nao) -25)
    (= (maxhwangle nao) 0))
  (:goal (carry nao redcup grp)))
