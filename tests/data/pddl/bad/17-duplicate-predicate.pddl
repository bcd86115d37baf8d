(define (domain d)
  (:predicates (p ?x) (q) (P ?y)))
