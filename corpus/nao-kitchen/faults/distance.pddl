; optimal-cost: 2
; domain-file: ../domain.pddl
; cost-model: plan length (no :metric)
; reasoning: wp2 (25 cm) is the only waypoint with 15 < dist < 27 (wp0 60 cm,
;   wp3 12 cm, wp1 is the table itself) and -25 < -10 < 0, so the unique plan is
;   (goto nao wp0 wp2) (grip nao redcup wp2 wp1 grp).
; Fault scenario "distance" (paper section 5.5): the KB's maxdis is 27, the
; robot's true limit 23. Domain: ../domain.pddl. The unique plan fails on the
; robot (25 >= 23). Truth: distance-truth.pddl with truth-domain.pddl.
; truth: (= (maxdis grp) 23)
(define (problem nao-fault-distance-faulty)
  (:domain NAO)
  (:objects nao - robot grp - gripper redcup - thing wp0 wp1 wp2 wp3 - waypoint)
  (:init
    (atrobby nao wp0)
    (pos redcup wp1)
    (free nao grp)
    (= (dist_to wp0 wp1) 60)
    (= (dist_to wp1 wp1) 0)
    (= (dist_to wp2 wp1) 25)
    (= (dist_to wp3 wp1) 12)
    (= (mindis grp) 15)
    (= (maxdis grp) 27)
    (= (hwangle nao) -10)
    (= (minhwangle nao) -25)
    (= (maxhwangle nao) 0))
  (:goal (carry nao redcup grp)))
