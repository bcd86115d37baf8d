; A global constraint on a fluent that a process changes: the water must never pass 100
; degrees, so a plan that waits too long before pouring violates it while time passes.
(define (domain kettle)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (on) (poured))
  (:functions (temp))
  (:action switch-on
    :parameters ()
    :precondition (not (on))
    :effect (on))
  (:process heat
    :parameters ()
    :precondition (on)
    :effect (increase (temp) (* #t 10)))
  (:action pour
    :parameters ()
    :precondition (and (on) (>= (temp) 80))
    :effect (and (poured) (not (on))))
  (:constraint below-boiling
    :parameters ()
    :condition (<= (temp) 100)))
