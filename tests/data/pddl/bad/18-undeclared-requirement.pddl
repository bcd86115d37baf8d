(define (domain d)
  (:requirements :strips :numeric-fluents)
  (:predicates (on))
  (:functions (x))
  (:process drift
    :parameters ()
    :precondition (on)
    :effect (increase (x) (* #t 1))))
