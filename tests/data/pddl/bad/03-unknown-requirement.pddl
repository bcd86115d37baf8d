(define (domain d)
  (:requirements :typing :teleportation)
  (:predicates (p)))
