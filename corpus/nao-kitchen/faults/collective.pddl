; optimal-cost: 2
; domain-file: ../domain.pddl
; cost-model: plan length (no :metric)
; reasoning: wp2 (21 cm) is the only waypoint with 15 < dist < 23 and
;   -25 < -20 < 0, so the unique plan is
;   (goto nao wp0 wp2) (grip nao redcup wp2 wp1 grp).
; Fault scenario "collective" (paper section 5.5): each bound is right, but
; the KB ignores that the angle range narrows as the distance grows. At 21 cm
; the true lower angle bound is -25 + 2.6 * (21 - 15) = -9.4, so -20 fails:
; each value is normal alone, the combination is not.
; Domain: ../domain.pddl. Truth: collective-truth.pddl with truth-domain.pddl.
; truth: relationship (> (hwangle nao) (+ (minhwangle nao) (* 2.6 (- (dist_to ?w1 ?w2) (mindis grp)))))
(define (problem nao-fault-collective-faulty)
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
    (= (maxhwangle nao) 0))
  (:goal (carry nao redcup grp)))
