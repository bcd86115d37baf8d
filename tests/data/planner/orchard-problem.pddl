(define (problem orchard-1)
  (:domain orchard)
  (:init (= (age) 0))
  (:goal (harvested)))
