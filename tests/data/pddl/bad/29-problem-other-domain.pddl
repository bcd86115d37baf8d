; the domain-name mismatch is a warning; the undefined predicate in the goal is the error
(define (problem p) (:domain elsewhere)
  (:objects t1 - truck a - place)
  (:init (at t1 a))
  (:goal (parked t1)))
