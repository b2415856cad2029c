; unsolvable
; domain-file: truth-domain.pddl
; cost-model: plan length (no :metric)
; reasoning: only wp2 (21 cm) passes the distance rule, and there the angle
;   must exceed -25 + 2.6 * (21 - 15) = -9.4; -20 does not.
; The world of collective.pddl with the true knowledge (hwangle_narrowing 2.6);
; domain: truth-domain.pddl.
(define (problem nao-fault-collective-truth)
  (:domain NAO)
  (:objects nao - robot grp - gripper redcup - thing wp0 wp1 wp2 wp3 - waypoint)
  (:init
    (atrobby nao wp0)
    (pos redcup wp1)
    (free nao grp)
    (= (dist_to wp0 wp1) 60)
    (= (dist_to wp1 wp1) 0)
    (= (dist_to wp2 wp1) 21)
    (= (dist_to wp3 wp1) 12)
    (= (mindis grp) 15)
    (= (maxdis grp) 23)
    (= (hwangle nao) -20)
    (= (minhwangle nao) -25)
    (= (maxhwangle nao) 0)
    (= (hwangle_narrowing grp) 2.6))
  (:goal (carry nao redcup grp)))
