(define (problem finite)
  (:domain unreachable)
  (:init (= (clock) 0))
  (:goal (treasure)))
