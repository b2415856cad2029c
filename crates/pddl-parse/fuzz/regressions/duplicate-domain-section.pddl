(define (problem roverprob1234) (:domain Rover
	colour high34) (:domain Rover)
(:o)
(:init
	(v_frges))
)
