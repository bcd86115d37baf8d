; The power operator `(^ base exponent)`: a tank drains through an orifice at a rate
; proportional to the square root of its height (Torricelli), and a reading is possible
; once the squared height is at most 4. Integer and fractional exponents, in a process
; effect (non-linear), a precondition and an event.
(define (domain power)
  (:requirements :typing :fluents :time :negative-preconditions)
  (:types tank)
  (:predicates (open ?a - tank) (read ?a - tank) (low ?a - tank))
  (:functions (height ?a - tank) (k))
  (:action open-valve
    :parameters (?a - tank)
    :precondition (not (open ?a))
    :effect (open ?a))
  (:process drain
    :parameters (?a - tank)
    :precondition (and (open ?a) (> (height ?a) 0))
    :effect (decrease (height ?a) (* #t (* (k) (^ (height ?a) 0.5)))))
  (:event empty
    :parameters (?a - tank)
    :precondition (and (open ?a) (<= (^ (height ?a) 3) 1))
    :effect (and (not (open ?a)) (low ?a)))
  (:action take-reading
    :parameters (?a - tank)
    :precondition (and (open ?a) (<= (^ (height ?a) 2) 4))
    :effect (read ?a)))
