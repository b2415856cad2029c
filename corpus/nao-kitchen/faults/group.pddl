; optimal-cost: 2
; domain-file: ../domain.pddl
; cost-model: plan length (no :metric)
; reasoning: wp2 (24 cm) is the only waypoint with 15 < dist < 25 and -26
;   satisfies the faulty -27 < angle < 0, so the unique plan is
;   (goto nao wp0 wp2) (grip nao redcup wp2 wp1 grp).
; Fault scenario "group" (paper section 5.5): two bounds are wrong at once,
; maxdis 25 (truth 23) and minhwangle -27 (truth -25); both observed values
; (24 cm, -26 deg) are anomalies. (The paper's experiment fixes the angle at
; -20 and varies the distance; this instance makes both attributes fail.)
; Domain: ../domain.pddl. Truth: group-truth.pddl with truth-domain.pddl.
; truth: (= (maxdis grp) 23)
; truth: (= (minhwangle nao) -25)
(define (problem nao-fault-group-faulty)
  (:domain NAO)
  (:objects nao - robot grp - gripper redcup - thing wp0 wp1 wp2 wp3 - waypoint)
  (:init
    (atrobby nao wp0)
    (pos redcup wp1)
    (free nao grp)
    (= (dist_to wp0 wp1) 60)
    (= (dist_to wp1 wp1) 0)
    (= (dist_to wp2 wp1) 24)
    (= (dist_to wp3 wp1) 12)
    (= (mindis grp) 15)
    (= (maxdis grp) 25)
    (= (hwangle nao) -26)
    (= (minhwangle nao) -27)
    (= (maxhwangle nao) 0))
  (:goal (carry nao redcup grp)))
