; optimal-cost: 2
; domain-file: ../domain.pddl
; cost-model: plan length (no :metric)
; reasoning: wp2 (18 cm) is the only waypoint with 15 < dist < 23 and the
;   angle -27 satisfies the faulty -29 < angle < 0, so the unique plan is
;   (goto nao wp0 wp2) (grip nao redcup wp2 wp1 grp).
; Fault scenario "angle" (paper section 5.5): the KB's minhwangle is -29, the
; true limit -25; the distance is fixed at 18 cm as in the paper's experiment.
; Domain: ../domain.pddl. The plan fails on the robot (-27 <= -25).
; Truth: angle-truth.pddl with truth-domain.pddl.
; truth: (= (minhwangle nao) -25)
(define (problem nao-fault-angle-faulty)
  (:domain NAO)
  (:objects nao - robot grp - gripper redcup - thing wp0 wp1 wp2 wp3 - waypoint)
  (:init
    (atrobby nao wp0)
    (pos redcup wp1)
    (free nao grp)
    (= (dist_to wp0 wp1) 60)
    (= (dist_to wp1 wp1) 0)
    (= (dist_to wp2 wp1) 18)
    (= (dist_to wp3 wp1) 12)
    (= (mindis grp) 15)
    (= (maxdis grp) 23)
    (= (hwangle nao) -27)
    (= (minhwangle nao) -29)
    (= (maxhwangle nao) 0))
  (:goal (carry nao redcup grp)))
