(define (problem infinite)
  (:domain unreachable)
  (:init (ticking) (= (clock) 0))
  (:goal (treasure)))
