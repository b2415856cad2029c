; unsolvable
; domain-file: truth-domain.pddl
; cost-model: plan length (no :metric)
; reasoning: the angle -27 violates the true -25 < angle < 0, and the angle
;   does not depend on the waypoint, so grip is never applicable.
; The world of angle.pddl with the true knowledge; domain: truth-domain.pddl
; (hwangle_narrowing 0: the paper states this experiment's truth as the plain
; range 0 > angle > -25 at 18 cm).
(define (problem nao-fault-angle-truth)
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
    (= (minhwangle nao) -25)
    (= (maxhwangle nao) 0)
    (= (hwangle_narrowing grp) 0))
  (:goal (carry nao redcup grp)))
