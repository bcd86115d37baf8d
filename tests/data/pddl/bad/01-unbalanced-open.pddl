(define (domain d)
  (:requirements :typing :fluents :time :negative-preconditions)
  (:types block)
  (:predicates (on ?a - block ?b - block) (clear ?a - block))
  (:functions (height ?b - block))
  (:action stack
    :parameters (?a - block ?b - block)
    :precondition (and (clear ?a) (clear ?b)
    :effect (on ?a ?b))
