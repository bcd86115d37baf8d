; ENHSP's global state constraint: the walker must never stand on a hot cell. The shortest
; route (a, b, d) crosses the hot cell b; the constraint leaves the longer one (a, c, e, d).
(define (domain corridor)
  (:requirements :typing :negative-preconditions)
  (:types cell)
  (:predicates (at ?c - cell) (link ?a ?b - cell) (hot ?c - cell))
  (:action move
    :parameters (?a ?b - cell)
    :precondition (and (at ?a) (link ?a ?b))
    :effect (and (not (at ?a)) (at ?b)))
  (:constraint avoid-heat
    :parameters (?c - cell)
    :condition (not (and (at ?c) (hot ?c)))))
