(define (domain d)
  (:requirements :typing)
  (:types block)
  (:predicates (on ?a - block ?b - cylinder)))
