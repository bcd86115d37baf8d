; Dialect: a typed list with no space after the dash (`?a -tank`, `tank -object`).
(define (domain glued-dash)
  (:requirements :typing :fluents :negative-preconditions)
  (:types tank -object)
  (:predicates (full ?a -tank))
  (:functions (volume ?a -tank) -number)
  (:action fill
    :parameters (?a -tank)
    :precondition (not (full ?a))
    :effect (and (full ?a) (assign (volume ?a) 10))))
