; Dialect: a negated literal in `:init` (DiNo writes the false facts too).
(define (problem negated-init-1)
  (:domain unknown-requirement)
  (:objects hall - room)
  (:init (not (lit hall)))
  (:goal (lit hall)))
