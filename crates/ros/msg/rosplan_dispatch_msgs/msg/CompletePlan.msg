#completePlan message
ActionDispatch[] plan
