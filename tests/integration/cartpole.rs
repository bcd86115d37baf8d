//! CartPole's external-simulator protocol against the reference environment
//! tests/cartpole_env.py (Python standard library only): the same episodes as the
//! built-in simulator bit for bit in both presets, and a typed failure with its reason
//! for a process that exits mid-episode, hangs, prints garbage or reports an error.
//! Skipped (with a note on stderr) where `python3` is not installed.
//!
//! The episode benchmark of BENCHMARKS.md ("CartPole") is the ignored test
//! `bench_planned_episode`:
//! `cargo test --release --test integration cartpole::bench -- --ignored --nocapture`.

use hydra_exp::domains::cartpole::control::{ControlOptions, Controller};
use hydra_exp::domains::cartpole::dynamics::Physics;
use hydra_exp::domains::cartpole::env::{
    Action, CartPole, Change, Constant, EnvError, Environment, Novelty, Observation,
};
use hydra_exp::domains::cartpole::preset::Preset;
use hydra_exp::domains::cartpole::remote::RemoteCartPole;
use hydra_exp::domains::external::{ExternalError, ExternalSim};
use hydra_exp::world::preset::Fidelity;
use std::path::Path;
use std::time::{Duration, Instant};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn command(fidelity: Fidelity, hooks: &[&str]) -> Vec<String> {
    let mut c = vec![
        "python3".to_string(),
        root().join("tests/cartpole_env.py").display().to_string(),
        "--preset".into(),
        root()
            .join(format!(
                "domains/cartpole/fidelity/{}.yaml",
                fidelity.name()
            ))
            .display()
            .to_string(),
    ];
    c.extend(hooks.iter().map(|s| s.to_string()));
    c
}

fn remote(fidelity: Fidelity, hooks: &[&str], timeout: Duration) -> RemoteCartPole {
    let sim = ExternalSim::start(&command(fidelity, hooks), timeout).unwrap();
    RemoteCartPole::new(sim, Preset::shipped(fidelity).unwrap().physics)
}

/// Push against the pole's lean (from the observation, so both sides must agree on it).
fn lean(o: &Observation) -> Action {
    if o.0[2] + 0.5 * o.0[3] > 0.0 {
        Action::Right
    } else {
        Action::Left
    }
}

/// A policy: the push for an observation at a step index.
type Policy = dyn Fn(&Observation, usize) -> Action;

/// Every observation (as bits) and done flag of one episode under `policy`.
fn episode(
    env: &mut dyn Environment,
    seed: u64,
    novelty: &Novelty,
    policy: &Policy,
) -> Vec<([u64; 4], bool)> {
    let mut o = env.reset(seed, novelty).unwrap();
    let mut out = vec![(o.0.map(f64::to_bits), false)];
    for k in 0.. {
        let st = env.step(policy(&o, k)).unwrap();
        o = st.observation;
        out.push((o.0.map(f64::to_bits), st.done));
        if st.done {
            break;
        }
    }
    out
}

#[test]
fn the_python_reference_gives_the_built_in_episodes_bit_for_bit() {
    if !crate::common::have_python("cartpole: the external-simulator test") {
        return;
    }
    let novelties = [
        Novelty::none(),
        Novelty::none().with(Constant::Length, Change::Scale(4.0)),
        Novelty::none()
            .with(Constant::Gravity, Change::Set(12.0))
            .with(Constant::Friction, Change::Set(0.3))
            .with(Constant::Masspole, Change::Scale(2.0)),
    ];
    let lean_policy = |o: &Observation, _: usize| lean(o);
    // A fixed sequence, independent of the observations, that ends on a limit.
    let fixed = |_: &Observation, k: usize| {
        if (k * 7 + k / 3) % 5 < 3 {
            Action::Right
        } else {
            Action::Left
        }
    };
    let policies: [&Policy; 2] = [&lean_policy, &fixed];
    let mut steps = 0;
    for fidelity in Fidelity::ALL {
        let mut built_in = CartPole::new(Preset::shipped(fidelity).unwrap());
        let mut python = remote(fidelity, &[], Duration::from_secs(20));
        for (i, novelty) in novelties.iter().enumerate() {
            for seed in [0u64, 1, 12_345_678_901] {
                for policy in policies {
                    let a = episode(&mut built_in, seed, novelty, policy);
                    let b = episode(&mut python, seed, novelty, policy);
                    assert_eq!(a.len(), b.len(), "{fidelity:?} novelty {i} seed {seed}");
                    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
                        assert_eq!(x, y, "{fidelity:?} novelty {i} seed {seed} step {k}");
                    }
                    steps += a.len();
                }
            }
        }
    }
    // The comparison covered whole episodes, most of them the full 200 steps.
    assert!(steps > 4_000, "{steps}");
}

fn failure(hooks: &[&str], timeout: Duration) -> ExternalError {
    let mut env = remote(Fidelity::Medium, hooks, timeout);
    env.reset(3, &Novelty::none()).unwrap();
    for _ in 0..50 {
        match env.step(Action::Left) {
            Ok(st) if !st.done => {}
            Ok(_) => panic!("the episode ended before the failure"),
            Err(EnvError::External(e)) => {
                // The handle is dead afterwards: no further exchange is attempted.
                match env.step(Action::Left) {
                    Err(EnvError::External(ExternalError::Dead { .. })) => {}
                    other => panic!("after a failure: {other:?}"),
                }
                return e;
            }
            Err(e) => panic!("{e}"),
        }
    }
    panic!("no failure");
}

#[test]
fn a_process_that_exits_mid_episode_is_reported_with_status_and_stderr() {
    if !crate::common::have_python("cartpole: the external-simulator test") {
        return;
    }
    let e = failure(&["--fail-after", "4"], Duration::from_secs(20));
    match &e {
        ExternalError::Exited {
            during,
            status,
            stderr,
            ..
        } => {
            assert_eq!(during, "step 5");
            assert!(status.contains('3'), "{status}");
            assert!(stderr.contains("simulated crash mid-episode"), "{stderr}");
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("exited during step 5"), "{e}");
}

#[test]
fn a_process_that_hangs_is_killed_after_its_timeout() {
    if !crate::common::have_python("cartpole: the external-simulator test") {
        return;
    }
    // Start-up and the reset get a generous timeout, the steps 200 ms.
    let mut sim = ExternalSim::start(
        &command(Fidelity::Medium, &["--hang-after", "2"]),
        Duration::from_secs(20),
    )
    .unwrap();
    sim.reset(3, &Default::default()).unwrap();
    sim.set_timeout(Duration::from_millis(200));
    sim.step(&[1.0]).unwrap();
    sim.step(&[1.0]).unwrap();
    let t = Instant::now();
    match sim.step(&[1.0]) {
        Err(ExternalError::Timeout {
            during, timeout, ..
        }) => {
            assert_eq!(during, "step 3");
            assert_eq!(timeout, Duration::from_millis(200));
        }
        other => panic!("{other:?}"),
    }
    let waited = t.elapsed();
    assert!(
        waited >= Duration::from_millis(200) && waited < Duration::from_secs(5),
        "{waited:?}"
    );
    assert!(matches!(sim.step(&[1.0]), Err(ExternalError::Dead { .. })));
}

#[test]
fn a_process_that_prints_garbage_is_reported_with_the_line() {
    if !crate::common::have_python("cartpole: the external-simulator test") {
        return;
    }
    let e = failure(&["--garbage-after", "6"], Duration::from_secs(20));
    match &e {
        ExternalError::Garbage {
            during,
            line,
            expected,
            ..
        } => {
            assert_eq!(during, "step 7");
            assert_eq!(line, "this is not JSON");
            assert!(expected.contains(r#"{"obs""#), "{expected}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn an_error_reply_and_a_wrong_observation_size_are_typed() {
    if !crate::common::have_python("cartpole: the external-simulator test") {
        return;
    }
    // A step before any reset: the reference answers {"error": ...}.
    let mut sim =
        ExternalSim::start(&command(Fidelity::Medium, &[]), Duration::from_secs(20)).unwrap();
    match sim.step(&[1.0]) {
        Err(ExternalError::Remote {
            message, during, ..
        }) => {
            assert_eq!(during, "step 1");
            assert!(message.contains("no episode is running"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // A simulator of another shape (here `cat`-like echo of a fixed reply) is caught by
    // the CartPole adapter's size check.
    let script = r#"import sys
for line in sys.stdin:
    print('{"obs": [1.0, 2.0], "done": false}', flush=True)"#;
    let sim = ExternalSim::start(
        &["python3".into(), "-c".into(), script.into()],
        Duration::from_secs(20),
    )
    .unwrap();
    let mut env = RemoteCartPole::new(sim, Physics::GYMNASIUM);
    assert_eq!(
        env.reset(0, &Novelty::none()),
        Err(EnvError::ObservationSize { got: 2 })
    );
}

/// BENCHMARKS.md "CartPole": medium episodes with the planner-driven controller
/// (defaults: GBFS/h_add, horizon 20 steps, replanning every 5), one thread.
#[test]
#[ignore]
fn bench_planned_episode() {
    bench_one_call();
    if crate::common::have_python("cartpole: the external-simulator test") {
        // The protocol's cost: 200-step episodes through the Python reference (lean policy).
        let mut py = remote(Fidelity::Medium, &[], Duration::from_secs(20));
        let policy = |o: &Observation, _: usize| lean(o);
        let t = Instant::now();
        let mut steps = 0;
        for seed in 0..20 {
            steps += episode(&mut py, seed, &Novelty::none(), &policy).len() - 1;
        }
        let ms = t.elapsed().as_secs_f64() * 1e3;
        eprintln!(
            "python reference: {steps} steps in {ms:.1} ms, {:.1} µs per step (reply included)",
            ms * 1e3 / steps as f64
        );
    }
    for fidelity in Fidelity::ALL {
        let preset = Preset::shipped(fidelity).unwrap();
        for (k, horizon) in [(5u32, 20u32), (10, 20), (5, 10), (1, 20)] {
            bench_config(&preset, "", k, horizon);
        }
    }
    // Which of high's departures from the model costs the controller most.
    let high = Preset::shipped(Fidelity::High).unwrap();
    let mut no_delay = high.clone();
    no_delay.actuation.delay_steps = 0;
    bench_config(&no_delay, " without the delay", 5, 20);
    let mut no_noise = high.clone();
    no_noise.sensor.noise_sd = [0.0; 4];
    no_noise.sensor.quantum = [0.0; 4];
    bench_config(&no_noise, " without noise and quantisation", 5, 20);
    bench_with(&high, " assuming the delay", 5, 20, 1);
}

/// One planning call from a typical mid-episode state, with and without the grounding
/// (parse, check, ground) a new model costs; median of 200.
fn bench_one_call() {
    use hydra_exp::domains::cartpole::dynamics::State;
    use hydra_exp::domains::cartpole::problem::Snapshot;
    let now = Snapshot {
        state: State {
            x: 0.01,
            x_dot: 0.1,
            theta: 0.03,
            theta_dot: -0.1,
        },
        push: Action::Left,
    };
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut fresh = Vec::new();
    let mut again = Vec::new();
    let mut c = Controller::new(Physics::GYMNASIUM, 0.02, ControlOptions::default()).unwrap();
    for _ in 0..200 {
        let t = Instant::now();
        let mut f = Controller::new(Physics::GYMNASIUM, 0.02, ControlOptions::default()).unwrap();
        assert!(f.plan_from(&now).unwrap().is_some());
        fresh.push(t.elapsed().as_secs_f64() * 1e3);
        let t = Instant::now();
        assert!(c.plan_from(&now).unwrap().is_some());
        again.push(t.elapsed().as_secs_f64() * 1e3);
    }
    eprintln!(
        "one call (horizon 20): {:.3} ms with parse + check + ground, {:.3} ms on a grounded model; {} expansions",
        median(fresh),
        median(again),
        c.stats().expanded / u64::from(c.stats().plans)
    );
}

fn bench_config(preset: &Preset, variant: &str, k: u32, horizon: u32) {
    bench_with(preset, variant, k, horizon, 0);
}

fn bench_with(preset: &Preset, variant: &str, k: u32, horizon: u32, delay: u32) {
    let opts = ControlOptions {
        horizon_steps: horizon,
        replan_every: k,
        assumed_delay_steps: delay,
        ..ControlOptions::default()
    };
    let mut env = CartPole::new(preset.clone());
    let (mut times, mut lengths) = (Vec::new(), Vec::new());
    let (mut plans, mut expanded, mut unplanned) = (0u64, 0u64, 0u64);
    for seed in 0..50u64 {
        // A fresh controller per episode: the timing includes its one grounding.
        let t = Instant::now();
        let mut c = Controller::new(Physics::GYMNASIUM, preset.tau_s, opts.clone()).unwrap();
        let mut o = env.reset(seed, &Novelty::none()).unwrap();
        let mut n = 0u32;
        loop {
            let st = env.step(c.act(&o).unwrap()).unwrap();
            n += 1;
            o = st.observation;
            if st.done {
                break;
            }
        }
        times.push(t.elapsed().as_secs_f64() * 1e3);
        lengths.push(n);
        let s = c.stats();
        plans += u64::from(s.plans);
        expanded += s.expanded;
        unplanned += u64::from(s.unplanned_steps);
    }
    times.sort_by(f64::total_cmp);
    let total_ms: f64 = times.iter().sum();
    let steps: u32 = lengths.iter().sum();
    eprintln!(
        "{}{variant} k {k} horizon {horizon}: median {:.2} ms, max {:.2} ms per episode, {:.3} ms per plan; \
         {}/50 balanced {} steps, mean length {:.1}; {:.0} expansions per plan; {unplanned} \
         unplanned steps",
        preset.fidelity.name(),
        times[times.len() / 2],
        times[times.len() - 1],
        total_ms / plans.max(1) as f64,
        lengths.iter().filter(|&&n| n == preset.max_steps).count(),
        preset.max_steps,
        f64::from(steps) / 50.0,
        expanded as f64 / plans.max(1) as f64,
    );
}
