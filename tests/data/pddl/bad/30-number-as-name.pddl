(define (domain d)
  (:predicates (p ?x))
  (:action a :parameters (?x) :precondition (p 3) :effect (p ?x)))
