; Three markets, two goods, each dear where the other is cheap; the cart
; holds three. Starting with 5, the trader must grow its stake trip by trip.
(define (problem bazaar-2)
  (:domain bazaar)
  (:objects port town oasis - market silk salt - good)
  (:init (at port)
         (road port town) (road town port) (road town oasis) (road oasis town)
         (road oasis port) (road port oasis)
         (= (toll port town) 1) (= (toll town port) 1) (= (toll town oasis) 2)
         (= (toll oasis town) 2) (= (toll oasis port) 1) (= (toll port oasis) 1)
         (= (price silk port) 4) (= (price silk town) 6) (= (price silk oasis) 11)
         (= (price salt port) 5) (= (price salt town) 2) (= (price salt oasis) 3)
         (= (cash) 5) (= (room) 3) (= (carried silk) 0) (= (carried salt) 0))
  (:goal (>= (cash) 60)))
