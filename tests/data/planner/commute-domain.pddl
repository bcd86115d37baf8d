; Commuting actions: workers' `work` never interacts, so at one time point any order of
; the same works gives the same state, and breadth-first search may skip all but one
; order. `prepare` is independent of other workers' actions on paper, but its event
; `grab` takes the only token: whoever is prepared first holds it, so the order matters
; whenever the event fires (the happening is not quiet) and must not be pruned then.
(define (domain commute)
  (:requirements :typing :fluents :negative-preconditions :time)
  (:types worker)
  (:predicates (ready ?w - worker) (has ?w - worker))
  (:functions (done ?w - worker) (tokens))
  (:action work
    :parameters (?w - worker)
    :precondition (< (done ?w) 2)
    :effect (increase (done ?w) 1))
  (:action prepare
    :parameters (?w - worker)
    :precondition (not (ready ?w))
    :effect (ready ?w))
  (:event grab
    :parameters (?w - worker)
    :precondition (and (ready ?w) (not (has ?w)) (> (tokens) 0))
    :effect (and (has ?w) (decrease (tokens) 1))))
