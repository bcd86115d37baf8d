(define (problem p) (:domain base)
  (:objects t1 - truck a b - place)
  (:init (at t1 a) (= (fuel t1) 3))
  (:goal (and (at a t1) (flying t1))))
