(define (domain d)
  ; é: the two undefined predicates below sit after multi-byte characters on their line
  (:requirements :typing)
  (:types block)
  (:predicates (clear ?a - block))
  (:action stack :parameters (?a - block)
    :precondition (and (clear ?a) (prêt ?a) (holding ?a))
    :effect (clear ?a))
)
