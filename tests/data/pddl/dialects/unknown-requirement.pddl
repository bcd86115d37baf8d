; Dialect: a requirement flag no PDDL version defines (`:hybrid`), ignored.
(define (domain unknown-requirement)
  (:requirements :typing :hybrid :fluents)
  (:types room)
  (:predicates (lit ?r - room))
  (:action light
    :parameters (?r - room)
    :precondition ()
    :effect (lit ?r)))
