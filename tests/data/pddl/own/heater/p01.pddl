(define (problem heater-1)
  (:domain heater)
  (:init (= (temp) 10) (= (rate) 3))
  (:goal (and (done) (>= (temp) 18) (not (blown)))))
