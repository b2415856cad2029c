; unsolvable
; domain-file: truth-domain.pddl
; cost-model: plan length (no :metric)
; reasoning: 24 cm violates 15 < dist < 23 at wp2 (wp0 60, wp3 12 and wp1 0
;   cm fail too), and -26 violates -25 < angle < 0.
; The world of group.pddl with the true knowledge; domain: truth-domain.pddl.
(define (problem nao-fault-group-truth)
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
    (= (maxdis grp) 23)
    (= (hwangle nao) -26)
    (= (minhwangle nao) -25)
    (= (maxhwangle nao) 0)
    (= (hwangle_narrowing grp) 0))
  (:goal (carry nao redcup grp)))
