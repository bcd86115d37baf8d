; A rover on a line: each throttle adds 1 to its acceleration and each brake takes 1 away,
; within ±(max_acc); while it moves, position and speed change continuously (a process with
; two effects); it docks at rest. Written for the plan-validation tests that must run on
; any clone (tests/integration/pddl/plans.rs); (max_acc) is static, so grounding folds it
; unless asked to keep it.
(define (domain rover)
  (:requirements :typing :fluents :negative-preconditions :time)
  (:predicates (moving) (docked))
  (:functions (pos) (speed) (acc) (max_acc))
  (:action depart
    :parameters ()
    :precondition (and (not (moving)) (not (docked)))
    :effect (moving))
  (:action throttle
    :parameters ()
    :precondition (and (moving) (< (acc) (max_acc)))
    :effect (increase (acc) 1))
  (:action brake
    :parameters ()
    :precondition (and (moving) (> (acc) (- (max_acc))))
    :effect (decrease (acc) 1))
  (:process drive
    :parameters ()
    :precondition (moving)
    :effect (and (increase (pos) (* #t (speed))) (increase (speed) (* #t (acc)))))
  (:action dock
    :parameters ()
    :precondition (and (moving) (< (speed) 0.1) (> (speed) -0.1))
    :effect (and (not (moving)) (docked) (assign (acc) 0))))
