; The power operator in a durative action's continuous effect (non-linear: the fast heater
; warms at (temp + 1)^2 per time unit) and a global constraint over the compiled states:
; the water must stay at or below 20 degrees, which only the slow heater respects.
(define (domain heater)
  (:requirements :durative-actions :fluents :time :negative-preconditions)
  (:predicates (warm))
  (:functions (temp))
  (:durative-action heat-fast
    :parameters ()
    :duration (= ?duration 3)
    :condition (at start (not (warm)))
    :effect (and (increase (temp) (* #t (^ (+ (temp) 1) 2)))
                 (at end (warm))))
  (:durative-action heat-slow
    :parameters ()
    :duration (= ?duration 3)
    :condition (at start (not (warm)))
    :effect (and (increase (temp) (* #t 2))
                 (at end (warm))))
  (:constraint cap
    :parameters ()
    :condition (<= (temp) 20)))
