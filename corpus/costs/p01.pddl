; optimal-cost: 3
; cost-model: metric value, minimize (total-cost)
; reasoning: the truck drives a -> d. The direct road costs 5 (1 action), the
;   detour a -> b -> c -> d costs 1 + 1 + 1 = 3 (3 actions); there are no
;   airports and no other roads, so 3 is the cheapest while the shortest plan
;   has cost 5.
(define (problem costs-p01)
  (:domain costs)
  (:objects a b c d - location t1 - truck)
  (:init
    (truck-at t1 a)
    (road a b)
    (= (road-length a b) 1)
    (road b c)
    (= (road-length b c) 1)
    (road c d)
    (= (road-length c d) 1)
    (road a d)
    (= (road-length a d) 5)
    (= (total-cost) 0))
  (:goal (truck-at t1 d))
  (:metric minimize (total-cost)))
