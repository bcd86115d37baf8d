(define (problem kettle-1)
  (:domain kettle)
  (:init (= (temp) 20))
  (:goal (poured)))
