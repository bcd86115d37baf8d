hello world (this is not pddl)
