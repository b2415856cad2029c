(define (problem roverprob1234) (:domain Rover)
(:objects
	general - Lander
	colour high34) (:domain Rover)
(:obj_res low_res - Mode
 waypoint1 waypoint2 we
	)
(:init
	(visibnt2)
	(visible_frges))
)
