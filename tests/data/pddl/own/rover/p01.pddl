(define (problem rover-1)
  (:domain rover)
  (:init (= (pos) 0) (= (speed) 0) (= (acc) 0) (= (max_acc) 1))
  (:goal (and (docked) (>= (pos) 14) (<= (pos) 17))))
