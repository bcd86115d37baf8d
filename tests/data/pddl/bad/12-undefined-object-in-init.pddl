(define (problem p) (:domain base)
  (:objects t1 - truck a b - place)
  (:init (at t1 a) (at t2 b) (= (fuel t1) 10))
  (:goal (at t1 b)))
