(define (problem heater-1)
  (:domain heater)
  (:init (= (temp) 0))
  (:goal (and (warm) (>= (temp) 4))))
