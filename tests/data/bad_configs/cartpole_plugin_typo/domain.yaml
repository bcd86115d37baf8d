name: x
plugin: cartpol
pddl: a
