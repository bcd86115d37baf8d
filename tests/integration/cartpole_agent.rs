//! The CartPole agents over SAIL-ON trials (issue #19 acceptance): HYDRA detects a
//! single-constant novelty, repairs its model by the MMO search and scores like the oracle.
//!
//! The fast tests run short trials on a subset; the full measurement of docs/domains.md
//! ("Agents") is the ignored test
//! `cargo test --release --test integration cartpole_agent::measure -- --ignored --nocapture`.

use hydra_exp::domains::cartpole::agent::{
    run_trial, AgentOptions, EpisodeOutcome, TrialFailure, TrialPlan,
};
use hydra_exp::domains::cartpole::dynamics::Physics;
use hydra_exp::domains::cartpole::env::{CartPole, Change, Constant, Novelty};
use hydra_exp::domains::cartpole::numeric::{SplitMix64, Stream};
use hydra_exp::domains::cartpole::preset::Preset;
use hydra_exp::domains::cartpole::repair::CartMmo;
use hydra_exp::world::preset::Fidelity;
use hydra_exp::world::settings::AgentKind;
use std::time::Instant;

fn options(f: Fidelity) -> AgentOptions {
    match f {
        Fidelity::Medium => AgentOptions::medium(),
        Fidelity::High => AgentOptions::high(),
    }
}

/// The constants whose novelties scale them (friction's sets it: the prior has none).
const SCALED: [Constant; 5] = [
    Constant::Gravity,
    Constant::Masscart,
    Constant::Masspole,
    Constant::Length,
    Constant::ForceMag,
];

/// The single-constant novelties of the issue: four factors per scaled constant, two
/// friction values.
fn novelties() -> Vec<(String, Constant, Novelty)> {
    let mut v = Vec::new();
    for c in SCALED {
        for k in [0.5, 0.7, 1.5, 2.0] {
            v.push((
                format!("{} x{k}", c.name()),
                c,
                Novelty::none().with(c, Change::Scale(k)),
            ));
        }
    }
    for f in [0.2, 0.5] {
        v.push((
            format!("friction ={f}"),
            Constant::Friction,
            Novelty::none().with(Constant::Friction, Change::Set(f)),
        ));
    }
    v
}

/// One trial's plan: onset uniform on `onsets` from the trial seed.
fn plan(seed: u64, episodes: u32, onsets: (u32, u32), novelty: &Novelty) -> TrialPlan {
    let mut g = SplitMix64::new(seed ^ 0x5eed, Stream::Reset);
    let span = u64::from(onsets.1 - onsets.0 + 1);
    let onset = onsets.0 + (g.next_u64() % span) as u32;
    TrialPlan {
        episodes,
        onset: Some(onset),
        novelty: novelty.clone(),
        seed,
        max_steps: 200,
    }
}

fn trial(f: Fidelity, agent: AgentKind, plan: &TrialPlan) -> Vec<EpisodeOutcome> {
    let preset = Preset::shipped(f).unwrap();
    let truth = plan.novelty.apply(&preset.physics).unwrap();
    let mut env = CartPole::new(preset);
    run_trial(
        &mut env,
        &Physics::GYMNASIUM,
        0.02,
        &CartMmo::shipped_set(),
        agent,
        &options(f),
        plan,
        Some(&truth),
    )
    .unwrap()
}

/// What one novelty's trials of the three agents gave.
#[derive(Default, Debug)]
struct Tally {
    trials: u32,
    detected: u32,
    false_positive: u32,
    repaired_close: u32,
    score: [f64; 3],
    /// HYDRA's post-novelty mean without the onset episode (played before any repair).
    hydra_after_onset: f64,
    repairs: u32,
    post_episodes: u32,
    ms_per_episode: f64,
}

fn post_mean(o: &[EpisodeOutcome]) -> (f64, u32) {
    let post: Vec<f64> = o
        .iter()
        .filter(|e| e.novelty_active)
        .map(|e| e.score)
        .collect();
    (post.iter().sum::<f64>(), post.len() as u32)
}

fn tally(
    f: Fidelity,
    constant: Constant,
    novelty: &Novelty,
    seeds: std::ops::Range<u64>,
    episodes: u32,
    onsets: (u32, u32),
    agents: &[AgentKind],
) -> Tally {
    let preset = Preset::shipped(f).unwrap();
    let truth = constant.get(&novelty.apply(&preset.physics).unwrap());
    let delta = CartMmo::shipped(constant).delta;
    let mut t = Tally::default();
    let mut episodes_run = 0u32;
    let clock = Instant::now();
    for seed in seeds {
        let p = plan(seed, episodes, onsets, novelty);
        t.trials += 1;
        for &agent in agents {
            let o = trial(f, agent, &p);
            episodes_run += o.len() as u32;
            let (sum, n) = post_mean(&o);
            t.score[agent as usize] += sum;
            if agent == AgentKind::Hydra {
                t.post_episodes += n;
                t.repairs += o.iter().filter(|e| e.repaired).count() as u32;
                t.hydra_after_onset += o
                    .iter()
                    .filter(|e| e.novelty_active && Some(e.episode) != p.onset)
                    .map(|e| e.score)
                    .sum::<f64>();
                if o.iter().any(|e| e.detected && !e.novelty_active) {
                    t.false_positive += 1;
                }
                if std::env::var("VERBOSE").is_ok() {
                    for e in o.iter().filter(|e| e.detected) {
                        eprintln!(
                            "  {seed} ep{} C {:.3e} -> {:?} {:?} cand {}",
                            e.episode,
                            e.inconsistency,
                            e.inconsistency_after_repair,
                            e.repair_mmos,
                            e.repair_candidates
                        );
                    }
                }
                if o.iter().any(|e| e.detected && e.novelty_active) {
                    t.detected += 1;
                    let last = o.last().unwrap().model_after;
                    if (constant.get(&last) - truth).abs() <= delta * 1.000_001 {
                        t.repaired_close += 1;
                    }
                }
            }
        }
    }
    t.ms_per_episode = clock.elapsed().as_secs_f64() * 1e3 / f64::from(episodes_run.max(1));
    for s in &mut t.score {
        *s /= f64::from(t.post_episodes.max(1));
    }
    t.hydra_after_onset /= f64::from(t.post_episodes.saturating_sub(t.trials).max(1));
    t
}

/// Medium, every novelty, short trials (6 episodes, onset 1–3, two seeds): HYDRA detects
/// every novelty at its onset episode and never before, and its final model has the
/// changed constant within one MMO step of the truth, for all 22.
#[test]
fn medium_hydra_detects_every_novelty_and_repairs_the_constant() {
    let mut far = Vec::new();
    for (name, constant, n) in novelties() {
        let t = tally(
            Fidelity::Medium,
            constant,
            &n,
            0..2,
            6,
            (1, 3),
            &[AgentKind::Hydra],
        );
        assert_eq!(t.false_positive, 0, "{name}: {t:?}");
        assert_eq!(t.detected, t.trials, "{name}: {t:?}");
        if t.repaired_close < t.detected {
            eprintln!("{name}: {t:?}");
            far.push(name);
        }
    }
    assert!(
        far.is_empty(),
        "repaired constant off by more than one step: {far:?}"
    );
}

/// Medium, strengths between the MMOs' grid points (as the experiment's distributions draw
/// them), two seeds each: HYDRA's final model has the changed constant within one MMO step
/// of the truth, every time. Off the grid no model is below T, and the constants that nearly
/// mimic each other (cart mass, pole mass and push force enter the dynamics almost only
/// through their ratios) fit such an episode about as well as the changed one; the repair's
/// comparison of the single-aspect lines off the grid keeps it on the changed constant.
#[test]
fn medium_hydra_repairs_the_changed_constant_at_strengths_off_the_grid() {
    let mut far = Vec::new();
    for c in SCALED {
        for k in [0.63, 0.77, 1.37, 1.63] {
            let n = Novelty::none().with(c, Change::Scale(k));
            let t = tally(
                Fidelity::Medium,
                c,
                &n,
                0..2,
                6,
                (1, 3),
                &[AgentKind::Hydra],
            );
            assert_eq!((t.detected, t.false_positive), (2, 0), "{c:?} x{k}: {t:?}");
            if t.repaired_close < t.detected {
                far.push(format!("{} x{k}: {t:?}", c.name()));
            }
        }
    }
    assert!(far.is_empty(), "off by more than one step: {far:#?}");
}

/// Medium, a control trial: no novelty, no detection, no repair, the prior kept.
#[test]
fn medium_control_trial_never_detects() {
    let p = TrialPlan {
        episodes: 5,
        onset: None,
        novelty: Novelty::none(),
        seed: 9,
        max_steps: 200,
    };
    let o = trial(Fidelity::Medium, AgentKind::Hydra, &p);
    assert_eq!(o.len(), 5);
    for e in &o {
        assert!(!e.detected && !e.repaired, "{e:?}");
        assert!(e.inconsistency < 1e-4, "{e:?}");
        assert_eq!(e.model_after, Physics::GYMNASIUM);
        assert_eq!(e.steps, 200);
    }
}

/// The three agents on a novelty that makes the prior's controller lose the pole
/// (force_mag ×2): HYDRA detects it within the onset episode, repairs on the steps so far
/// and plays the rest of that episode with the repaired model, so its post-novelty score,
/// the onset episode included, is ≥ 0.95 of the oracle's and above the baseline's; the
/// repair is reported as net MMO applications; trials are bit-identical when repeated.
#[test]
fn medium_hydra_scores_like_the_oracle_where_the_baseline_falls() {
    let n = Novelty::none().with(Constant::ForceMag, Change::Scale(2.0));
    let p = TrialPlan {
        episodes: 10,
        onset: Some(2),
        novelty: n,
        seed: 4,
        max_steps: 200,
    };
    let hydra = trial(Fidelity::Medium, AgentKind::Hydra, &p);
    let base = trial(Fidelity::Medium, AgentKind::Baseline, &p);
    let oracle = trial(Fidelity::Medium, AgentKind::Oracle, &p);
    let mean = |o: &[EpisodeOutcome]| o.iter().map(|e| e.score).sum::<f64>() / o.len() as f64;
    let (h, b, or) = (mean(&hydra[2..]), mean(&base[2..]), mean(&oracle[2..]));
    assert!(
        h >= 0.95 * or && h > b + 0.3,
        "hydra {h} baseline {b} oracle {or}"
    );
    let first = &hydra[2];
    assert!(first.detected && first.repaired, "{first:?}");
    // Repaired at the first check (step 10), it keeps the pole up longer than the prior.
    assert!(first.steps > base[2].steps, "{first:?} {:?}", base[2]);
    assert_eq!(first.repair_mmos.as_deref(), Some("force_mag +10"));
    assert!(
        first.inconsistency_after_repair.unwrap() < 1e-4,
        "{first:?}"
    );
    assert_eq!(first.model_after.force_mag, 20.0);
    assert!(hydra[3..].iter().all(|e| !e.detected), "{hydra:?}");
    assert!(hydra[..2].iter().all(|e| !e.detected && !e.novelty_active));
    assert!(base[2..].iter().all(|e| e.detected && !e.repaired));
    assert!(oracle.iter().all(|e| !e.detected), "{oracle:?}");
    assert_eq!(trial(Fidelity::Medium, AgentKind::Hydra, &p), hydra);
}

/// Medium, issue #19's score criterion on every fixed-strength novelty (×0.5, ×0.7, ×1.5,
/// ×2 of each constant, friction 0.2 and 0.5): over short trials (5 episodes, onset 1,
/// two seeds), HYDRA's post-novelty mean score, the onset episode included, is ≥ 0.95 of
/// the oracle's.
#[test]
fn medium_hydra_is_within_five_percent_of_the_oracle_from_the_onset_episode_on() {
    let mut below = Vec::new();
    for (name, constant, n) in novelties() {
        let t = tally(
            Fidelity::Medium,
            constant,
            &n,
            0..2,
            5,
            (1, 1),
            &[AgentKind::Hydra, AgentKind::Oracle],
        );
        let (h, o) = (
            t.score[AgentKind::Hydra as usize],
            t.score[AgentKind::Oracle as usize],
        );
        if h < 0.95 * o {
            below.push(format!("{name}: hydra {h:.3} oracle {o:.3}"));
        }
    }
    assert!(below.is_empty(), "{below:?}");
}

/// High, short trials: two clearly visible novelties (C above its floor) and three that
/// lie inside C's noise floor (pole mass ×1.5 and ×0.7, friction 0.5; found by the shift
/// test) are detected at or after the onset in every trial, with no detection before it
/// (`AgentOptions::high`); control trials of 12 episodes never detect.
#[test]
fn high_hydra_detects_without_false_positives() {
    for (c, k, episodes) in [
        (Constant::Length, 2.0, 6),
        (Constant::ForceMag, 0.7, 6),
        (Constant::Masspole, 1.5, 8),
        (Constant::Masspole, 0.7, 8),
    ] {
        let n = Novelty::none().with(c, Change::Scale(k));
        let t = tally(
            Fidelity::High,
            c,
            &n,
            0..3,
            episodes,
            (2, 3),
            &[AgentKind::Hydra],
        );
        assert_eq!((t.detected, t.false_positive), (3, 0), "{c:?} x{k}: {t:?}");
        assert!(t.repairs >= 3, "{t:?}");
    }
    let n = Novelty::none().with(Constant::Friction, Change::Set(0.5));
    let t = tally(
        Fidelity::High,
        Constant::Friction,
        &n,
        0..3,
        8,
        (2, 3),
        &[AgentKind::Hydra],
    );
    assert_eq!(
        (t.detected, t.false_positive),
        (3, 0),
        "friction 0.5: {t:?}"
    );
    for seed in 0..3 {
        let p = TrialPlan {
            episodes: 12,
            onset: None,
            novelty: Novelty::none(),
            seed: 100 + seed,
            max_steps: 200,
        };
        let o = trial(Fidelity::High, AgentKind::Hydra, &p);
        for e in &o {
            assert!(!e.detected && !e.repaired, "{e:?}");
            assert!(e.shift_z < 6.0, "{e:?}");
        }
        assert_eq!(o[11].model_after, Physics::GYMNASIUM);
    }
}

/// BENCHMARKS.md "CartPole agents": one repair's cost on recorded medium episodes (median of
/// 20) and a 20-episode HYDRA trial's cost per episode.
#[test]
#[ignore]
fn bench_repair() {
    use hydra_exp::domains::cartpole::control::Controller;
    use hydra_exp::domains::cartpole::env::{Environment, Observation};
    use hydra_exp::domains::cartpole::repair::{repair, RepairOptions};
    let preset = Preset::shipped(Fidelity::Medium).unwrap();
    let opts = AgentOptions::medium();
    for (c, k) in [
        (Constant::ForceMag, 0.5),
        (Constant::ForceMag, 0.63),
        (Constant::Masscart, 0.63),
        (Constant::Gravity, 2.0),
        (Constant::Length, 4.0),
        (Constant::Length, 14.0),
        (Constant::Masspole, 0.5),
    ] {
        let n = Novelty::none().with(c, Change::Scale(k));
        let mut env = CartPole::new(preset.clone());
        let mut ctl = Controller::new(Physics::GYMNASIUM, 0.02, opts.control.clone()).unwrap();
        let mut obs: Vec<Observation> = vec![env.reset(11, &n).unwrap()];
        let mut pushes = Vec::new();
        loop {
            let a = ctl.act(obs.last().unwrap()).unwrap();
            let st = env.step(a).unwrap();
            pushes.push(a);
            obs.push(st.observation);
            if st.done {
                break;
            }
        }
        for mult in [vec![1, 2, 4, 8, 16, 32], vec![1]] {
            let ro = RepairOptions {
                threshold: opts.threshold,
                budget: opts.repair_budget,
                multipliers: mult.clone(),
            };
            let mut times = Vec::new();
            let mut last = None;
            for _ in 0..20 {
                let t = Instant::now();
                let r = repair(
                    &Physics::GYMNASIUM,
                    0.02,
                    &opts.measure(),
                    &obs,
                    &pushes,
                    &CartMmo::shipped_set(),
                    &ro,
                )
                .unwrap();
                times.push(t.elapsed().as_secs_f64() * 1e3);
                last = Some(r);
            }
            times.sort_by(f64::total_cmp);
            let r = last.unwrap();
            eprintln!(
                "| {} x{k} | {mult:?} | {} steps | {} | {} | {:.2e} | {:.2} ms |",
                c.name(),
                pushes.len(),
                r.mmos,
                r.candidates,
                r.inconsistency,
                times[10]
            );
        }
    }
    for f in Fidelity::ALL {
        let n = Novelty::none().with(Constant::Length, Change::Scale(2.0));
        let p = plan(3, 20, (3, 12), &n);
        let t = Instant::now();
        let o = trial(f, AgentKind::Hydra, &p);
        let ms = t.elapsed().as_secs_f64() * 1e3;
        let steps: u32 = o.iter().map(|e| e.steps).sum();
        eprintln!(
            "{f:?} HYDRA trial (length x2, onset {:?}): {:.1} ms per episode, {steps} steps, {} repairs",
            p.onset,
            ms / 20.0,
            o.iter().filter(|e| e.repaired).count()
        );
    }
}

/// A failing environment ends the trial with the episodes before it and the reason.
#[test]
fn a_failure_keeps_the_completed_episodes() {
    let preset = Preset::shipped(Fidelity::Medium).unwrap();
    let mut env = CartPole::new(preset);
    let bad = Novelty::none().with(Constant::Masspole, Change::Scale(-1.0));
    let p = TrialPlan {
        episodes: 4,
        onset: Some(2),
        novelty: bad,
        seed: 1,
        max_steps: 200,
    };
    let e = run_trial(
        &mut env,
        &Physics::GYMNASIUM,
        0.02,
        &CartMmo::shipped_set(),
        AgentKind::Hydra,
        &AgentOptions::medium(),
        &p,
        None,
    )
    .unwrap_err();
    assert_eq!(e.completed.len(), 2);
    assert_eq!(e.episode, 2);
    assert!(matches!(*e.reason, TrialFailure::Env(_)), "{e}");
    assert!(e.to_string().contains("masspole"), "{e}");
}

/// The measurement of docs/domains.md "Agents": every novelty (or those whose name
/// contains `NOVELTY`), `TRIALS` trials of 20 episodes (onset uniform on 3–12), the three
/// agents, both presets (or `FIDELITY`).
#[test]
#[ignore]
fn measure() {
    let trials: u64 = std::env::var("TRIALS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10);
    let fids: Vec<Fidelity> = match std::env::var("FIDELITY").as_deref() {
        Ok("medium") => vec![Fidelity::Medium],
        Ok("high") => vec![Fidelity::High],
        _ => Fidelity::ALL.to_vec(),
    };
    for f in fids {
        eprintln!("\n{f:?}, {trials} trials of 20 episodes, onset U{{3..12}}");
        eprintln!("| novelty | detected | FP trials | repaired ±1 step | repairs/trial | hydra | hydra after the onset episode | baseline | oracle | ms/episode |");
        eprintln!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        let (mut det, mut fp, mut close, mut tr) = (0, 0, 0, 0);
        let only = std::env::var("NOVELTY").unwrap_or_default();
        for (name, constant, n) in novelties() {
            if !name.contains(&only) {
                continue;
            }
            let t = tally(f, constant, &n, 0..trials, 20, (3, 12), &AgentKind::ALL);
            eprintln!(
                "| {name} | {}/{} | {} | {}/{} | {:.1} | {:.3} | {:.3} | {:.3} | {:.3} | {:.1} |",
                t.detected,
                t.trials,
                t.false_positive,
                t.repaired_close,
                t.detected,
                f64::from(t.repairs) / f64::from(t.trials),
                t.score[AgentKind::Hydra as usize],
                t.hydra_after_onset,
                t.score[AgentKind::Baseline as usize],
                t.score[AgentKind::Oracle as usize],
                t.ms_per_episode
            );
            det += t.detected;
            fp += t.false_positive;
            close += t.repaired_close;
            tr += t.trials;
        }
        eprintln!("total: detected {det}/{tr}, FP trials {fp}/{tr}, repaired within one step {close}/{det}");
    }
}

/// Separation of the inconsistency measures on high (docs/domains.md "Agents"): one
/// episode per (novelty, seed) under the prior's controller assuming the delay; C under
/// several measures. `cargo test --release --test integration cartpole_agent::high_separation -- --ignored --nocapture`
#[test]
#[ignore]
fn high_separation() {
    use hydra_exp::domains::cartpole::control::Controller;
    use hydra_exp::domains::cartpole::env::{Action, Environment, Observation};
    use hydra_exp::domains::cartpole::expect::Measure;
    let preset = Preset::shipped(Fidelity::High).unwrap();
    let opts = AgentOptions::high();
    let m = |window: usize, gamma: f64, scale: [f64; 4]| Measure {
        delay: 1,
        window,
        gamma,
        scale,
    };
    let measures: Vec<(&str, Measure)> = vec![
        ("w5 g.9", m(5, 0.9, [1.0; 4])),
        ("w3 g1", m(3, 1.0, [1.0; 4])),
        ("w4 g1", m(4, 1.0, [1.0; 4])),
        ("w5 g1", m(5, 1.0, [1.0; 4])),
        ("w8 g.9", m(8, 0.9, [1.0; 4])),
        ("w5 g.9 x/th down", m(5, 0.9, [4.0, 1.0, 4.0, 1.0])),
        ("w5 g.9 sqrt sd", m(5, 0.9, [0.45, 1.0, 0.32, 1.0])),
    ];
    let seeds = 0..20u64;
    let mut rows = vec![("none".to_string(), Novelty::none())];
    rows.extend(novelties().into_iter().map(|(n, _, v)| (n, v)));
    let mut table: Vec<Vec<Vec<f64>>> = Vec::new();
    for (_, n) in &rows {
        let mut per_measure = vec![Vec::new(); measures.len()];
        for seed in seeds.clone() {
            let mut env = CartPole::new(preset.clone());
            let mut c = Controller::new(Physics::GYMNASIUM, 0.02, opts.control.clone()).unwrap();
            let mut obs: Vec<Observation> = vec![env.reset(seed * 7919 + 1, n).unwrap()];
            let mut pushes: Vec<Action> = Vec::new();
            loop {
                let a = c.act(obs.last().unwrap()).unwrap();
                let st = env.step(a).unwrap();
                pushes.push(a);
                obs.push(st.observation);
                if st.done {
                    break;
                }
            }
            for (i, (_, m)) in measures.iter().enumerate() {
                per_measure[i].push(
                    m.inconsistency(&Physics::GYMNASIUM, 0.02, &obs, &pushes)
                        .unwrap(),
                );
            }
        }
        table.push(per_measure);
    }
    for (i, (name, _)) in measures.iter().enumerate() {
        let none = &table[0][i];
        let max_none = none.iter().cloned().fold(0.0, f64::max);
        let mean_none = none.iter().sum::<f64>() / none.len() as f64;
        eprintln!("\n{name}: none mean {mean_none:.4} max {max_none:.4}");
        let mut line = String::new();
        for (r, (rn, _)) in rows.iter().enumerate().skip(1) {
            let v = &table[r][i];
            let min = v.iter().cloned().fold(f64::INFINITY, f64::min);
            let above = v.iter().filter(|&&x| x > max_none).count();
            line += &format!("{rn}: {:.2} ({above}/{}); ", min / max_none, v.len());
        }
        eprintln!("  min/max_none (episodes above max none): {line}");
    }
}
