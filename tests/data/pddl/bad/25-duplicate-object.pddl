(define (problem p) (:domain base)
  (:objects t1 - truck a b - place A - place)
  (:init (at t1 a))
  (:goal (at t1 b)))
