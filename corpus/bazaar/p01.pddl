; One good, two markets: spices bought at the port for 3 sell for 7 in town.
(define (problem bazaar-1)
  (:domain bazaar)
  (:objects port town - market spice - good)
  (:init (at port) (road port town) (road town port)
         (= (toll port town) 1) (= (toll town port) 1)
         (= (price spice port) 3) (= (price spice town) 7)
         (= (cash) 6) (= (room) 2) (= (carried spice) 0))
  (:goal (>= (cash) 20)))
