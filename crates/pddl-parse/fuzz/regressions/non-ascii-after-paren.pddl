(define (problem roverprob1234) (:domain Rover
	colour high34) (˛omain Rover)
(:o)
(:init
	(v_frges))
)
