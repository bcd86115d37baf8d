; Unreachable goals. `treasure` is never added by anything; `lock` is toggled by actions
; (a finite state space), while `clock` grows forever (an infinite one).
(define (domain unreachable)
  (:requirements :typing :fluents :negative-preconditions :time)
  (:predicates (locked) (treasure) (ticking))
  (:functions (clock))
  (:action lock
    :parameters ()
    :precondition (not (locked))
    :effect (locked))
  (:action unlock
    :parameters ()
    :precondition (locked)
    :effect (not (locked)))
  (:action dig
    :parameters ()
    :precondition (and (locked) (< (clock) 0))
    :effect (treasure))
  (:process tick
    :parameters ()
    :precondition (ticking)
    :effect (increase (clock) (* #t 1))))
