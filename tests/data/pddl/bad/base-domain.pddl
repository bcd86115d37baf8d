; Valid domain that the problem cases of this corpus are checked against.
(define (domain base)
  (:requirements :typing :fluents :time :negative-preconditions)
  (:types vehicle place - object truck - vehicle)
  (:predicates (at ?v - vehicle ?p - place) (moving ?v - vehicle))
  (:functions (fuel ?v - vehicle) (dist ?p1 - place ?p2 - place))
  (:action go
    :parameters (?v - vehicle ?from - place ?to - place)
    :precondition (and (at ?v ?from) (> (fuel ?v) 0))
    :effect (and (not (at ?v ?from)) (moving ?v) (decrease (fuel ?v) (dist ?from ?to))))
  (:process drive
    :parameters (?v - vehicle)
    :precondition (moving ?v)
    :effect (decrease (fuel ?v) (* #t 1))))
