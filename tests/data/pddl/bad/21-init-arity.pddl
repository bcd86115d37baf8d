(define (problem p) (:domain base)
  (:objects t1 - truck a b - place)
  (:init (at t1) (= (fuel t1 a) 10))
  (:goal (at t1 b)))
