; optimal-cost: 8
; cost-model: metric value, minimize (total-cost)
; reasoning: deliver p1 from a to e: load (1) + a route a -> e + unload (1).
;   Routes: fly a -> e costs 10 (shortest plan, 3 actions, cost 12); road a -> e
;   costs 9 (cost 11); a -> b -> e costs 2 + 6 = 8 (cost 10); a -> b -> c -> d -> e
;   costs 2 + 1 + 1 + 2 = 6, total 1 + 6 + 1 = 8 in 6 actions. Every other route
;   is longer (b -> a is the only way back and costs 2).
(define (problem costs-p02)
  (:domain costs)
  (:objects a b c d e - location t1 - truck p1 - package)
  (:init
    (truck-at t1 a)
    (pkg-at p1 a)
    (airport a)
    (airport e)
    (road a b)
    (= (road-length a b) 2)
    (road b a)
    (= (road-length b a) 2)
    (road b c)
    (= (road-length b c) 1)
    (road c d)
    (= (road-length c d) 1)
    (road d e)
    (= (road-length d e) 2)
    (road b e)
    (= (road-length b e) 6)
    (road a e)
    (= (road-length a e) 9)
    (= (total-cost) 0))
  (:goal (pkg-at p1 e))
  (:metric minimize (total-cost)))
