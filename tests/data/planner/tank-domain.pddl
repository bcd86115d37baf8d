; Process integration: while the valve is open the level rises by 2 per time unit; the
; tank must be closed with a level of at least 10. An overflow event (level > 14) breaks it.
(define (domain tank)
  (:requirements :typing :fluents :negative-preconditions :time)
  (:predicates (open) (closed) (broken))
  (:functions (level))
  (:action open-valve
    :parameters ()
    :precondition (and (not (open)) (not (closed)))
    :effect (open))
  (:action close-valve
    :parameters ()
    :precondition (and (open) (>= (level) 10))
    :effect (and (not (open)) (closed)))
  (:process filling
    :parameters ()
    :precondition (open)
    :effect (increase (level) (* #t 2)))
  (:event overflow
    :parameters ()
    :precondition (and (> (level) 14) (not (broken)))
    :effect (broken)))
