; unsolvable
; domain-file: truth-domain.pddl
; cost-model: plan length (no :metric)
; reasoning: under the true bound maxdis 23 no waypoint satisfies
;   15 < dist < 23 (wp2 25 cm, wp3 12 cm, wp0 60 cm, wp1 0 cm).
; The world of distance.pddl with the true knowledge; domain: truth-domain.pddl
; (hwangle_narrowing 0: independent ranges, as in the paper's experiment).
(define (problem nao-fault-distance-truth)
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
    (= (maxdis grp) 23)
    (= (hwangle nao) -10)
    (= (minhwangle nao) -25)
    (= (maxhwangle nao) 0)
    (= (hwangle_narrowing grp) 0))
  (:goal (carry nao redcup grp)))
