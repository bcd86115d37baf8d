; Dialect: whitespace between `?` and a variable's name, as in `(? g - gen)`.
(define (domain spaced-variable)
  (:requirements :typing :fluents)
  (:types gen)
  (:predicates (running ? g - gen))
  (:functions (fuel ?g - gen))
  (:action start
    :parameters (? g - gen)
    :precondition (>= (fuel ? g) 1)
    :effect (running ?g)))
