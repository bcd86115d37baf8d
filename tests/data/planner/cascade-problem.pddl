(define (problem cascade-1)
  (:domain cascade)
  (:init (= (fired) 0))
  (:goal (and (c) (= (fired) 3))))
