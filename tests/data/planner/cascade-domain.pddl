; Event cascades: one action starts a chain of three events; each event's effect enables
; the next, and all fire at the same time point as the action.
(define (domain cascade)
  (:requirements :typing :fluents :negative-preconditions :time)
  (:predicates (pushed) (a) (b) (c))
  (:functions (fired))
  (:action push
    :parameters ()
    :precondition (not (pushed))
    :effect (pushed))
  (:event first
    :parameters ()
    :precondition (and (pushed) (not (a)))
    :effect (and (a) (increase (fired) 1)))
  (:event second
    :parameters ()
    :precondition (and (a) (not (b)))
    :effect (and (b) (increase (fired) 1)))
  (:event third
    :parameters ()
    :precondition (and (b) (not (c)))
    :effect (and (c) (increase (fired) 1))))
