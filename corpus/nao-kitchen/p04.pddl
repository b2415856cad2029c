; optimal-cost: 2
; cost-model: plan length (no :metric)
; reasoning: the bounds are strict (Figure 9), so wp2 at exactly 23 cm and
;   wp3 at exactly 15 cm fail the distance rule; wp4 at 22.5 cm passes, and the
;   angle -24.5 deg is inside -25 < angle < 0. The only plan is
;   (goto nao wp0 wp4) (grip nao redcup wp4 wp1 grp).
; Boundary values and decimals: checks strict comparisons.
(define (problem nao-kitchen-p04)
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
    (= (dist_to wp0 wp1) 55.5)
    (= (dist_to wp1 wp1) 0)
    (= (dist_to wp2 wp1) 23)
    (= (dist_to wp3 wp1) 15)
    (= (dist_to wp4 wp1) 22.5)
    (= (mindis grp) 15)
    (= (maxdis grp) 23)
    (= (hwangle nao) -24.5)
    (= (minhwangle nao) -25)
    (= (maxhwangle nao) 0))
  (:goal (carry nao redcup grp)))
