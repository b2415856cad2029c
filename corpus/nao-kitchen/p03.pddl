; optimal-cost: 2
; cost-model: plan length (no :metric)
; reasoning: the goal cup is the blue one at wp5 on the second table; the only
;   waypoint within 15 < dist < 23 of wp5 is wp4 (19 cm), so the plan is
;   (goto nao wp0 wp4) (grip nao bluecup wp4 wp5 grp). wp2 is a good grip
;   position for the red cup only, which is not wanted.
; Two cups on two tables, true bounds.
(define (problem nao-kitchen-p03)
  (:domain NAO)
  (:objects
    nao - robot
    grp - gripper
    redcup bluecup - thing
    wp0 wp1 wp2 wp3 wp4 wp5 - waypoint)
  (:init
    (atrobby nao wp0)
    (pos redcup wp1)
    (pos bluecup wp5)
    (free nao grp)
    ; wp1: red cup's place; wp5: blue cup's place
    (= (dist_to wp0 wp1) 70)
    (= (dist_to wp0 wp5) 80)
    (= (dist_to wp1 wp1) 0)
    (= (dist_to wp1 wp5) 90)
    (= (dist_to wp2 wp1) 18)
    (= (dist_to wp2 wp5) 40)
    (= (dist_to wp3 wp1) 45)
    (= (dist_to wp3 wp5) 30)
    (= (dist_to wp4 wp1) 50)
    (= (dist_to wp4 wp5) 19)
    (= (dist_to wp5 wp1) 90)
    (= (dist_to wp5 wp5) 0)
    (= (mindis grp) 15)
    (= (maxdis grp) 23)
    (= (hwangle nao) -5)
    (= (minhwangle nao) -25)
    (= (maxhwangle nao) 0))
  (:goal (carry nao bluecup grp)))
