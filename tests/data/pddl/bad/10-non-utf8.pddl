(define (domain d)
  ; commentaire: été
  (:predicates (p)))
