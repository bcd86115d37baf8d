; HYDRA's hand-written PDDL+ model of the strike mission (PAPER.tex, "Agent Architecture").
;
; Grid world, time in ticks (plan with delta 1): positions are numeric fluents in cells,
; x east and y north; distances are Euclidean between cell centres, compared squared.
; Each aircraft acts at most once per tick: an action clears `ready`, the `recover`
; process counts the tick and the `ready-again` event restores it. Fuel burns while
; airborne. Entering an engager's weapon range is modelled as being shot down (the
; `engaged` event), so plans keep clear of every range the model knows. Zones are
; pre-declared slots (inactive while far off the grid): repair moves and resizes them by
; numeric changes only, so a repaired problem grounds to the same operators.
;
; Every MMO variable of mmo.yaml is a function or predicate here: red_weapon_range,
; enemy_hp, no_fire_near, the zone fluents zx/zy/zone_radius, comm_radius.
(define (domain military)
  (:requirements :typing :fluents :negative-preconditions :disjunctive-preconditions
                 :universal-preconditions :conditional-effects :time :processes :events)
  (:types aircraft enemy zone direction - object)
  (:predicates
    (alive ?a - aircraft)
    (airborne ?a - aircraft)
    (landed ?a - aircraft)
    (ready ?a - aircraft)
    (engager ?e - enemy)
    (objective ?e - enemy)
    (destroyed ?e - enemy)
    (no_fire_near ?e - enemy)
    (environment_zone ?z - zone)
    (no_fly_zone ?z - zone))
  (:functions
    (x ?a - aircraft) (y ?a - aircraft)
    (fuel ?a - aircraft) (missiles ?a - aircraft) (weapon_range ?a - aircraft)
    (clock ?a - aircraft)
    (dx ?d - direction) (dy ?d - direction)
    (ex ?e - enemy) (ey ?e - enemy)
    (enemy_hp ?e - enemy) (red_weapon_range ?e - enemy) (salvos ?e - enemy)
    (zx ?z - zone) (zy ?z - zone) (zone_radius ?z - zone)
    (grid_width) (grid_height)
    (home_x) (home_y) (relay_x) (relay_y)
    (comm_radius) (relay_radius)
    (protected_destroyed))

  ; One cell in direction ?d, staying on the grid and out of every active zone.
  (:action move
    :parameters (?a - aircraft ?d - direction)
    :precondition (and (alive ?a) (airborne ?a) (ready ?a) (> (fuel ?a) 0)
      (>= (+ (x ?a) (dx ?d)) 0) (< (+ (x ?a) (dx ?d)) (grid_width))
      (>= (+ (y ?a) (dy ?d)) 0) (< (+ (y ?a) (dy ?d)) (grid_height))
      (forall (?z - zone)
        (> (+ (* (- (+ (x ?a) (dx ?d)) (zx ?z)) (- (+ (x ?a) (dx ?d)) (zx ?z)))
              (* (- (+ (y ?a) (dy ?d)) (zy ?z)) (- (+ (y ?a) (dy ?d)) (zy ?z))))
           (* (zone_radius ?z) (zone_radius ?z)))))
    :effect (and (not (ready ?a))
      (increase (x ?a) (dx ?d))
      (increase (y ?a) (dy ?d))))

  ; A release at ?e: within weapon range and linked (directly to HOME, or through the
  ; relay). A protected entity within collateral distance of ?e dies with it.
  (:action fire
    :parameters (?a - aircraft ?e - enemy)
    :precondition (and (alive ?a) (airborne ?a) (ready ?a) (> (missiles ?a) 0)
      (not (destroyed ?e))
      (<= (+ (* (- (x ?a) (ex ?e)) (- (x ?a) (ex ?e))) (* (- (y ?a) (ey ?e)) (- (y ?a) (ey ?e))))
          (* (weapon_range ?a) (weapon_range ?a)))
      (or (<= (+ (* (- (x ?a) (home_x)) (- (x ?a) (home_x))) (* (- (y ?a) (home_y)) (- (y ?a) (home_y))))
              (* (comm_radius) (comm_radius)))
          (and (<= (+ (* (- (relay_x) (home_x)) (- (relay_x) (home_x))) (* (- (relay_y) (home_y)) (- (relay_y) (home_y))))
                   (* (comm_radius) (comm_radius)))
               (<= (+ (* (- (x ?a) (relay_x)) (- (x ?a) (relay_x))) (* (- (y ?a) (relay_y)) (- (y ?a) (relay_y))))
                   (* (relay_radius) (relay_radius))))))
    :effect (and (not (ready ?a))
      (decrease (missiles ?a) 1)
      (decrease (enemy_hp ?e) 1)
      (when (no_fire_near ?e) (increase (protected_destroyed) 1))))

  ; Landing at HOME ends the aircraft's mission.
  (:action land
    :parameters (?a - aircraft)
    :precondition (and (alive ?a) (airborne ?a) (ready ?a)
      (= (x ?a) (home_x)) (= (y ?a) (home_y)))
    :effect (and (not (airborne ?a)) (landed ?a) (not (ready ?a))))

  (:process recover
    :parameters (?a - aircraft)
    :precondition (and (airborne ?a) (not (ready ?a)))
    :effect (increase (clock ?a) (* #t 1)))

  (:event ready-again
    :parameters (?a - aircraft)
    :precondition (and (airborne ?a) (not (ready ?a)) (>= (clock ?a) 1))
    :effect (and (ready ?a) (assign (clock ?a) 0)))

  (:process burn
    :parameters (?a - aircraft)
    :precondition (and (alive ?a) (airborne ?a))
    :effect (decrease (fuel ?a) (* #t 1)))

  ; An aircraft inside a live engager's range is lost to one of its salvos (SIMULATION.md
  ; §3.1: a salvo kills at most one aircraft; events of a round see each other's effects,
  ; so two aircraft entering together cost one salvo each while salvos last).
  (:event engaged
    :parameters (?a - aircraft ?e - enemy)
    :precondition (and (alive ?a) (airborne ?a) (engager ?e) (not (destroyed ?e)) (> (salvos ?e) 0)
      (<= (+ (* (- (x ?a) (ex ?e)) (- (x ?a) (ex ?e))) (* (- (y ?a) (ey ?e)) (- (y ?a) (ey ?e))))
          (* (red_weapon_range ?e) (red_weapon_range ?e))))
    :effect (and (not (alive ?a)) (not (airborne ?a)) (decrease (salvos ?e) 1)))

  (:event enemy-destroyed
    :parameters (?e - enemy)
    :precondition (and (not (destroyed ?e)) (<= (enemy_hp ?e) 0))
    :effect (destroyed ?e))

  ; Out of fuel away from HOME: the aircraft diverts and is out of the mission.
  (:event fuel-out
    :parameters (?a - aircraft)
    :precondition (and (alive ?a) (airborne ?a) (<= (fuel ?a) 0))
    :effect (and (not (airborne ?a))))
)
