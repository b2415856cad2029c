; optimal-cost: 2
; cost-model: plan length (no :metric)
; reasoning: goto then grip is needed (start wp0 is 60 cm away); with the
;   refined maxdis 23 only wp4 (20 cm) satisfies 15 < dist < 23, so the only
;   optimal plan is the paper's Figure 12:
;   (goto nao wp0 wp4) (grip nao redcup wp4 wp1 grp).
; p01 after ADKRA refined (= (maxdis grp) 27) to 23 (Figure 10).
(define (problem nao-kitchen-p02)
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
    (= (dist_to wp0 wp1) 60)
    (= (dist_to wp1 wp1) 0)
    (= (dist_to wp2 wp1) 25)
    (= (dist_to wp3 wp1) 31)
    (= (dist_to wp4 wp1) 20)
    (= (mindis grp) 15)
    (= (maxdis grp) 23)
    (= (hwangle nao) -10)
    (= (minhwangle nao) -25)
    (= (maxhwangle nao) 0))
  (:goal (carry nao redcup grp)))
