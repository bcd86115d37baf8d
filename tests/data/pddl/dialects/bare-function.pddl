; Dialect: 0-ary functions without parentheses, as an effect's target and in expressions.
(define (domain bare-function)
  (:requirements :fluents :time)
  (:functions (soc) (demand) (supply))
  (:process discharge
    :parameters ()
    :precondition (> soc 0)
    :effect (decrease soc (* #t (- (demand) (supply))))))
