; optimal-cost: 8
; cost-model: metric value, minimize (total-cost)
; reasoning: p1 goes a -> c, p2 goes c -> a, the truck starts at a. Loads and
;   unloads cost 4 in total. p2 can only be loaded at c and delivered at a,
;   so the truck must travel a -> c and afterwards c -> a; each direction
;   costs at least 2 (via b; the direct road costs 4, flying 10). Hence
;   cost >= 4 + 2 + 2 = 8, reached by load p1, drive a b, drive b c, unload p1,
;   load p2, drive c b, drive b a, unload p2 (8 actions). The shortest plan
;   (6 actions, the direct roads) costs 12.
(define (problem costs-p03)
  (:domain costs)
  (:objects a b c - location t1 - truck p1 p2 - package)
  (:init
    (truck-at t1 a)
    (pkg-at p1 a)
    (pkg-at p2 c)
    (airport a)
    (airport c)
    (road a b)
    (= (road-length a b) 1)
    (road b a)
    (= (road-length b a) 1)
    (road b c)
    (= (road-length b c) 1)
    (road c b)
    (= (road-length c b) 1)
    (road a c)
    (= (road-length a c) 4)
    (road c a)
    (= (road-length c a) 4)
    (= (total-cost) 0))
  (:goal (and (pkg-at p1 c) (pkg-at p2 a)))
  (:metric minimize (total-cost)))
