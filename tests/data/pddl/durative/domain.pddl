; Every durative-action construct the reader, checks, compilation and validator support
; (tests/integration/pddl/durative.rs): a fixed duration and duration inequalities,
; `?duration` in effects, at start / over all / at end conditions and effects, continuous
; effects with #t, beside an instantaneous action, a process-free event and a timed literal
; in the problems.
(define (domain workshop)
  (:requirements :typing :fluents :durative-actions :duration-inequalities :time
                 :negative-preconditions :timed-initial-literals)
  (:types machine)
  (:predicates (idle ?m - machine) (busy ?m - machine) (done ?m - machine)
               (polished ?m - machine) (inspected ?m - machine) (powered) (open)
               (alarm))
  (:functions (heat ?m - machine) (limit ?m - machine) (work) (hours))

  (:durative-action bake
    :parameters (?m - machine)
    :duration (= ?duration 4)
    :condition (and (at start (idle ?m))
                    (at start (open))
                    (over all (powered))
                    (over all (<= (heat ?m) (limit ?m)))
                    (at end (>= (heat ?m) 6)))
    :effect (and (at start (not (idle ?m)))
                 (at start (busy ?m))
                 (increase (heat ?m) (* #t 2))
                 (at end (done ?m))
                 (at end (not (busy ?m)))
                 (at end (increase (hours) ?duration))))

  (:durative-action cool
    :parameters (?m - machine)
    :duration (and (>= ?duration 1) (<= ?duration 3))
    :condition (and (at start (done ?m))
                    (at end (>= (heat ?m) 6)))
    :effect (and (decrease (heat ?m) (* #t 1))
                 (at end (increase (work) (* 10 ?duration)))))

  (:action polish
    :parameters (?m - machine)
    :precondition (busy ?m)
    :effect (polished ?m))

  (:action inspect
    :parameters (?m - machine)
    :precondition (and (done ?m) (>= (work) 20))
    :effect (inspected ?m))

  (:action cut-power
    :parameters ()
    :precondition (powered)
    :effect (not (powered)))

  (:event overheat
    :parameters (?m - machine)
    :precondition (and (> (heat ?m) 100) (not (alarm)))
    :effect (alarm))
)
