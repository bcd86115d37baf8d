; An action applicable only after time passes: the fruit ages by 1 per time unit, an event
; makes it ripe at age 3, and only ripe fruit can be harvested.
(define (domain orchard)
  (:requirements :typing :fluents :negative-preconditions :time)
  (:predicates (ripe) (harvested))
  (:functions (age))
  (:process ageing
    :parameters ()
    :precondition (not (harvested))
    :effect (increase (age) (* #t 1)))
  (:event ripen
    :parameters ()
    :precondition (and (>= (age) 3) (not (ripe)))
    :effect (ripe))
  (:action harvest
    :parameters ()
    :precondition (and (ripe) (not (harvested)))
    :effect (harvested)))
