; CartPole as a PDDL+ domain for HYDRA (issue #19): the cart is pushed left or right with
; |F| = force_mag every step; a process integrates the equations of motion of
; src/domains/cartpole/dynamics.rs (gymnasium's CartPole-v1 plus viscous cart friction);
; events end the run when the pole or the cart leaves the planning limits. Goal (written
; by src/domains/cartpole/problem.rs): the clock reaches the horizon and nothing fell.
;
; With Δt = τ the planner's time step (effects from the same pre-state, then events) is
; gymnasium's explicit Euler step: x += τ·ẋ, ẋ += τ·ẍ, θ += τ·θ̇, θ̇ += τ·θ̈.
;
; PDDL+ has no trigonometry. On |θ| ≤ 12° = 0.20944 rad (the episode limit: a state
; beyond it ends the episode, and the planning limits are tighter) the model uses the
; alternating Taylor polynomials, whose error is at most the first omitted term:
;   sin θ ≈ θ·(1 − θ²/6)     |error| ≤ θ⁵/120 ≤ 3.36e-6   (1.6e-5 of sin 12°)
;   cos θ ≈ 1 − θ²/2         |error| ≤ θ⁴/24  ≤ 8.02e-5   (8.2e-5 of cos 12°)
; (src/domains/cartpole/control.rs tests both bounds on a grid of |θ| ≤ 12°.) Below,
; SIN stands for (* (theta) (- 1 (/ (* (theta) (theta)) 6))) and COS for
; (- 1 (/ (* (theta) (theta)) 2)), written out in full because PDDL+ has no macros.
;
;   temp = (F − friction·ẋ + m_p·l·θ̇²·SIN) / (m_c + m_p)
;   θ̈    = (g·SIN − COS·temp) / (l·(4/3 − m_p·COS² / (m_c + m_p)))
;   ẍ    = temp − m_p·l·θ̈·COS / (m_c + m_p)
;
; The constants (gravity, masscart, masspole, length, force_mag, friction) are the
; agent's model: the MMOs of mmo.yaml change them, the problem file sets them.
(define (domain cartpole)
  (:requirements :fluents :time :negative-preconditions :disjunctive-preconditions)
  (:predicates
    (fallen)                          ; a planning limit was crossed
  )
  (:functions
    (x) (x_dot) (theta) (theta_dot)   ; the state, m, m/s, rad, rad/s
    (force)                           ; the push now applied, ±force_mag (N)
    (clock)                           ; seconds since the plan's start
    (horizon)                         ; the goal's clock value
    (gravity) (masscart) (masspole) (length) (force_mag) (friction)
    (theta_limit) (x_limit)           ; planning limits (rad, m)
  )

  (:action push_left
    :parameters ()
    :precondition (and (not (fallen)) (> (force) 0))
    :effect (assign (force) (* -1 (force_mag))))

  (:action push_right
    :parameters ()
    :precondition (and (not (fallen)) (< (force) 0))
    :effect (assign (force) (force_mag)))

  (:process motion
    :parameters ()
    :precondition (not (fallen))
    :effect (and
      (increase (x) (* #t (x_dot)))
      (increase (theta) (* #t (theta_dot)))
      ; ẋ += Δt·ẍ, ẍ = temp − m_p·l·θ̈·COS/(m_c + m_p)
      (increase (x_dot) (* #t
        (- (/ (+ (- (force) (* (friction) (x_dot)))
                 (* (* (masspole) (length)) (* (* (theta_dot) (theta_dot))
                    (* (theta) (- 1 (/ (* (theta) (theta)) 6))))))
              (+ (masscart) (masspole)))
           (/ (* (* (* (masspole) (length))
                    (/ (- (* (gravity) (* (theta) (- 1 (/ (* (theta) (theta)) 6))))
                          (* (- 1 (/ (* (theta) (theta)) 2))
                             (/ (+ (- (force) (* (friction) (x_dot)))
                                   (* (* (masspole) (length)) (* (* (theta_dot) (theta_dot))
                                      (* (theta) (- 1 (/ (* (theta) (theta)) 6))))))
                                (+ (masscart) (masspole)))))
                       (* (length) (- (/ 4 3)
                          (/ (* (masspole) (* (- 1 (/ (* (theta) (theta)) 2))
                                              (- 1 (/ (* (theta) (theta)) 2))))
                             (+ (masscart) (masspole)))))))
                 (- 1 (/ (* (theta) (theta)) 2)))
              (+ (masscart) (masspole))))))
      ; θ̇ += Δt·θ̈, θ̈ = (g·SIN − COS·temp)/(l·(4/3 − m_p·COS²/(m_c + m_p)))
      (increase (theta_dot) (* #t
        (/ (- (* (gravity) (* (theta) (- 1 (/ (* (theta) (theta)) 6))))
              (* (- 1 (/ (* (theta) (theta)) 2))
                 (/ (+ (- (force) (* (friction) (x_dot)))
                       (* (* (masspole) (length)) (* (* (theta_dot) (theta_dot))
                          (* (theta) (- 1 (/ (* (theta) (theta)) 6))))))
                    (+ (masscart) (masspole)))))
           (* (length) (- (/ 4 3)
              (/ (* (masspole) (* (- 1 (/ (* (theta) (theta)) 2))
                                  (- 1 (/ (* (theta) (theta)) 2))))
                 (+ (masscart) (masspole))))))))
      (increase (clock) (* #t 1))))

  (:event pole_fell
    :parameters ()
    :precondition (and (not (fallen))
                       (or (> (theta) (theta_limit)) (< (theta) (* -1 (theta_limit)))))
    :effect (fallen))

  (:event cart_left_track
    :parameters ()
    :precondition (and (not (fallen))
                       (or (> (x) (x_limit)) (< (x) (* -1 (x_limit)))))
    :effect (fallen))
)
