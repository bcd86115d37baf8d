; A room and a heater: while the heater runs the temperature rises by (rate) a time unit
; (a process); above 30 the fuse blows (an event). Written for the plan-validation tests
; that must run on any clone (tests/integration/pddl/plans.rs).
(define (domain heater)
  (:requirements :typing :fluents :negative-preconditions :time)
  (:predicates (on) (done) (blown))
  (:functions (temp) (rate))
  (:action switch-on
    :parameters ()
    :precondition (and (not (on)) (not (done)))
    :effect (on))
  (:action switch-off
    :parameters ()
    :precondition (on)
    :effect (and (not (on)) (done)))
  (:process heating
    :parameters ()
    :precondition (on)
    :effect (increase (temp) (* #t (rate))))
  (:event fuse
    :parameters ()
    :precondition (and (> (temp) 30) (not (blown)))
    :effect (blown)))
