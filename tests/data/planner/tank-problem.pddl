(define (problem tank-1)
  (:domain tank)
  (:init (= (level) 0))
  (:goal (and (closed) (not (broken)))))
