//! `hydra-exp sim`: one battle flown along a scripted route, recorded. Writes the
//! trajectory (`trajectory.jsonl`, schema in docs/simulation.md) and the battlefield map
//! (`map.svg`) and prints a short outcome summary.
//!
//! The route file (ROUTE.yaml, schema in [`crate::config::route`]) is checked against the
//! scenario: unknown keys, bad moves, unknown entities or aircraft, a relay or a route off
//! the grid exit 2 with file:line.
//! Exit codes: 0 the battle ran (whatever its outcome), 2 bad input or unwritable output.

use super::exit;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::config::diag::{render_all, ConfigError, KeyPath};
use crate::config::load::{deserialize_collect, load_with_extends};
use crate::config::novelty::{Novelty, NoveltyFile, NoveltyParams};
use crate::config::validate::{check_novelty, check_novelty_params, parse_route, Checker};
use crate::config::{self, DomainFolder};
use crate::domains::military::novelty::NoveltyError;
use crate::domains::military::sim::high::route::run_scripted_high;
use crate::domains::military::sim::high::HighSim;
use crate::domains::military::sim::map::{self, MapText};
use crate::domains::military::sim::medium::route::{run_scripted, ScriptedPlan};
use crate::domains::military::sim::medium::MediumSim;
use crate::domains::military::sim::observation::Survey;
use crate::domains::military::sim::trace::{Recorder, Trace, TraceHeader};
use crate::domains::military::sim::truth::{BattleOutcome, Fate, GroundTruth, NoveltyInstance};
use crate::domains::military::sim::{AgentView, Simulator};
use crate::rng::BattleKey;
use crate::world::{format_moves, route_cells, Dir8};
use crate::world::{Cell, Scenario};
use crate::world::{Fidelity, NoveltyVariant};

/// Arguments of `sim` (as parsed by clap).
pub(super) struct SimArgs<'a> {
    pub scenario: &'a Path,
    pub route: &'a Path,
    pub novelty: Option<&'a Path>,
    pub strength: Option<f64>,
    pub high: bool,
    pub seed: u64,
    pub trial: u32,
    pub battle: u32,
    pub every: Option<u64>,
    pub out: &'a Path,
}

/// A checked route: the file's values resolved against the scenario.
struct Route {
    name: String,
    moves: Vec<Dir8>,
    target: String,
    shooter: String,
    shots: u32,
    relay: Option<Cell>,
}

/// Reads ROUTE.yaml with the configuration loader (strict keys, located errors) and
/// checks it against the scenario the battle flies on.
fn load_route(path: &Path, scenario: &Scenario) -> Result<Route, Vec<ConfigError>> {
    let file = config::load_route(path, Some(scenario))?;
    // The checks passed, so the moves parse and every step is one of the eight moves.
    let moves = parse_route(&file.moves)
        .unwrap_or_default()
        .into_iter()
        .filter_map(|d| Dir8::ALL.into_iter().find(|m| m.delta() == d))
        .collect();
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok(Route {
        name: file.name.unwrap_or(stem),
        moves,
        target: file.target,
        shooter: file
            .shooter
            .or_else(|| scenario.aircraft.first().map(|a| a.id.clone()))
            .unwrap_or_default(),
        shots: file.shots,
        relay: file.relay,
    })
}

/// Loads a novelty file and types it against the scenario, as an experiment's novelty
/// list would (strict keys, strength checks, entity references).
fn load_novelty(path: &Path, scenario: &Scenario) -> Result<Novelty, Vec<ConfigError>> {
    let doc = load_with_extends(path, None, &|_, _| {})?;
    let mut diags = Vec::new();
    let Some(file) = deserialize_collect::<NoveltyFile>(&doc, &KeyPath::root(), &mut diags) else {
        return Err(diags);
    };
    check_novelty(&mut Checker::new(&doc, KeyPath::root(), &mut diags), &file);
    let at = KeyPath::root().key("params");
    let d = &mut diags;
    let params = match file.variant {
        NoveltyVariant::NoFireEntity => {
            deserialize_collect(&doc, &at, d).map(NoveltyParams::NoFireEntity)
        }
        NoveltyVariant::SamRange => deserialize_collect(&doc, &at, d).map(NoveltyParams::SamRange),
        NoveltyVariant::SamMobile => {
            deserialize_collect(&doc, &at, d).map(NoveltyParams::SamMobile)
        }
        NoveltyVariant::TargetHardening => {
            deserialize_collect(&doc, &at, d).map(NoveltyParams::TargetHardening)
        }
        NoveltyVariant::NoFireZone => {
            deserialize_collect(&doc, &at, d).map(NoveltyParams::NoFireZone)
        }
        NoveltyVariant::CommShrink => {
            deserialize_collect(&doc, &at, d).map(NoveltyParams::CommShrink)
        }
        NoveltyVariant::WeatherZone => {
            deserialize_collect(&doc, &at, d).map(NoveltyParams::WeatherZone)
        }
        NoveltyVariant::DroneSwarm => {
            deserialize_collect(&doc, &at, d).map(NoveltyParams::DroneSwarm)
        }
        NoveltyVariant::PatrolShift => {
            deserialize_collect(&doc, &at, d).map(NoveltyParams::PatrolShift)
        }
        NoveltyVariant::AdvancedFighter => {
            deserialize_collect(&doc, &at, d).map(NoveltyParams::AdvancedFighter)
        }
    };
    if let Some(p) = &params {
        check_novelty_params(
            &mut Checker::new(&doc, KeyPath::root(), &mut diags),
            p,
            scenario,
        );
    }
    match params {
        Some(params) if diags.is_empty() => Ok(Novelty {
            name: file.name.clone().unwrap_or_else(|| {
                path.file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| file.variant.name().to_string())
            }),
            class: file.class,
            variant: file.variant,
            onset: file.onset,
            strength: file.strength,
            params,
        }),
        _ => Err(diags),
    }
}

/// The domain whose presets the battle uses, and the scenario: SCENARIO is a domain
/// folder (its own scenario) or a scenario file inside one.
fn load_battlefield(path: &Path) -> Result<(DomainFolder, Scenario), Vec<ConfigError>> {
    if path.is_dir() {
        let d = config::load_domain(path, None)?;
        let s = d.scenario.clone();
        return Ok((d, s));
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let scenario = config::load_scenario(path, None)?;
    if !dir.join("domain.yaml").is_file() {
        return Err(vec![ConfigError::file_level(
            &path.display().to_string(),
            format!(
                "no domain.yaml next to the scenario (in {}): the fidelity presets come from the domain folder",
                dir.display()
            ),
        )
        .expected("SCENARIO = a domain folder (domains/military) or a scenario file inside one")]);
    }
    let domain = config::load_domain(&dir, None)?;
    Ok((domain, scenario))
}

fn bad(err: &mut dyn Write, diags: &[ConfigError]) -> i32 {
    let _ = write!(err, "{}", render_all(diags));
    exit::BAD_INPUT
}

/// A recorded battle.
struct Flown {
    trace: Trace,
    outcome: BattleOutcome,
    survey: Survey,
}

fn fly<S, F>(
    sim: S,
    every: u64,
    key: BattleKey,
    scenario: &Scenario,
    novelty: Option<&NoveltyInstance>,
    route: &Route,
    run: F,
) -> Result<Flown, String>
where
    S: Simulator + crate::domains::military::sim::trace::Inspect + GroundTruth,
    F: Fn(&mut AgentView<'_, Recorder<S>>, &Survey, &ScriptedPlan),
{
    let mut rec = Recorder::new(sim, every);
    let survey = rec.reset(key, scenario, novelty);
    let mut plan = ScriptedPlan::strike(
        &survey,
        &format_moves(&route.moves),
        &route.target,
        &route.shooter,
        route.shots as usize,
    )
    .map_err(|e| e.to_string())?;
    plan.relay = route.relay;
    run(&mut AgentView::new(&mut rec), &survey, &plan);
    let trace = rec.trace().cloned().ok_or("the battle was not recorded")?;
    Ok(Flown {
        trace,
        outcome: rec.outcome(),
        survey,
    })
}

pub(super) fn sim(a: &SimArgs<'_>, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let inputs = match load_inputs(a, err) {
        Ok(i) => i,
        Err(code) => return code,
    };
    if a.high && inputs.route.relay.is_some() {
        let _ = writeln!(
            err,
            "note: the route's relay is not modelled at high fidelity; the UAV flies to the scenario relay"
        );
    }
    let flown = match fly_battle(a, &inputs) {
        Ok(f) => f,
        Err(e) => {
            let _ = writeln!(err, "error: {}: {e}", a.route.display());
            return exit::BAD_INPUT;
        }
    };
    let report = Report::of(a, &inputs, &flown);
    let traj_path = a.out.join("trajectory.jsonl");
    let map_path = a.out.join("map.svg");
    let jsonl = flown.trace.to_jsonl(&report.header, &flown.outcome);
    let svg = map::render(&flown.trace, &report.map);
    if let Err(e) = write_outputs(a.out, &[(&traj_path, &jsonl), (&map_path, &svg)]) {
        let _ = writeln!(err, "error: cannot write the outputs: {e}");
        return exit::BAD_INPUT;
    }
    for l in &report.lines {
        let _ = writeln!(out, "{l}");
    }
    let _ = writeln!(
        out,
        "wrote {} ({} lines) and {}",
        traj_path.display(),
        jsonl.lines().count(),
        map_path.display()
    );
    exit::OK
}

/// What a `sim` battle flies: the checked battlefield, route and novelty.
struct Inputs {
    domain: DomainFolder,
    scenario: Scenario,
    route: Route,
    novelty: Option<Novelty>,
    instance: Option<NoveltyInstance>,
}

/// Stage 1: the battlefield, the route and the novelty, each checked; a bad one is
/// reported on `err` and gives the exit code.
fn load_inputs(a: &SimArgs<'_>, err: &mut dyn Write) -> Result<Inputs, i32> {
    let (domain, scenario) = load_battlefield(a.scenario).map_err(|d| bad(err, &d))?;
    let route = load_route(a.route, &scenario).map_err(|d| bad(err, &d))?;
    let novelty = match a.novelty {
        None => None,
        Some(p) => Some(load_novelty(p, &scenario).map_err(|d| bad(err, &d))?),
    };
    if a.strength.is_some() && novelty.is_none() {
        let _ = writeln!(err, "error: --strength needs --novelty FILE");
        return Err(exit::BAD_INPUT);
    }
    let instance = match &novelty {
        None => None,
        Some(n) => Some(
            crate::domains::military::novelty::instantiate_acting(n, a.strength, &scenario, a.seed, a.trial).map_err(
                |e| {
                    let _ = match e {
                        NoveltyError::StrengthOutOfBounds { strength, min, max } => writeln!(
                            err,
                            "error: --strength {strength} is outside the novelty's bounds [{min}, {max}]"
                        ),
                        e => writeln!(err, "error: {e}"),
                    };
                    exit::BAD_INPUT
                },
            )?,
        ),
    };
    Ok(Inputs {
        domain,
        scenario,
        route,
        novelty,
        instance,
    })
}

/// Stage 2: the battle, recorded, at the fidelity asked for.
fn fly_battle(a: &SimArgs<'_>, i: &Inputs) -> Result<Flown, String> {
    let key = BattleKey {
        seed: a.seed,
        trial: a.trial,
        battle: a.battle,
        // The column of a campaign of this novelty, so `sim` replays a campaign's battle.
        column: crate::rng::column_of(
            i.novelty
                .as_ref()
                .map_or(crate::rng::CONTROL_COLUMN, |n| n.variant.name()),
        ),
    };
    let retry = i.domain.medium.fire.retry_ticks;
    let cell_m = i.scenario.cell_km * 1000.0;
    if a.high {
        fly(
            HighSim::new(i.domain.high.clone()),
            a.every.unwrap_or(10),
            key,
            &i.scenario,
            i.instance.as_ref(),
            &i.route,
            |view, survey, plan| {
                run_scripted_high(view, survey, plan, cell_m, &mut |_| {});
            },
        )
    } else {
        fly(
            MediumSim::new(i.domain.medium.clone()),
            a.every.unwrap_or(1),
            key,
            &i.scenario,
            i.instance.as_ref(),
            &i.route,
            |view, survey, plan| {
                run_scripted(view, survey, plan, retry, &mut |_| {});
            },
        )
    }
}

/// Stage 3: what is written and printed about a flown battle.
struct Report {
    header: TraceHeader,
    map: MapText,
    lines: Vec<String>,
}

impl Report {
    fn of(a: &SimArgs<'_>, i: &Inputs, flown: &Flown) -> Self {
        let (scenario, route) = (&i.scenario, &i.route);
        let fidelity = if a.high {
            Fidelity::High
        } else {
            Fidelity::Medium
        }
        .name();
        let novelty_text = match (&i.novelty, &i.instance) {
            (Some(n), Some(inst)) => {
                let variant = if n.name == n.variant.name() {
                    String::new()
                } else {
                    format!("{} ", n.variant.name())
                };
                format!(
                    "novelty {} ({variant}{} = {})",
                    n.name,
                    n.strength.param,
                    trim(inst.applied)
                )
            }
            _ => "no novelty".to_string(),
        };
        let header = TraceHeader {
            scenario: scenario.name.clone(),
            fidelity: fidelity.into(),
            seed: a.seed,
            trial: a.trial,
            battle: a.battle,
            novelty: i.novelty.as_ref().map(|n| n.name.clone()),
            novelty_active: flown.outcome.novelty_active,
            novelty_applied: i.instance.as_ref().map(|inst| inst.applied),
            route: format_moves(&route.moves),
        };
        let summary = summary_lines(flown, route);
        let map = MapText {
            title: format!("{} · {fidelity} fidelity · {novelty_text}", scenario.name),
            subtitle: format!(
                "seed {} · trial {} · battle {} · route {} ({}): {} × {} at {}",
                a.seed,
                a.trial,
                a.battle,
                route.name,
                format_moves(&route.moves),
                route.shooter,
                route.shots,
                route.target
            ),
            planned: route_cells(flown.survey.home, &route.moves),
            // The legend column is narrow: one clause per line.
            notes: summary
                .iter()
                .flat_map(|l| l.split("; ").map(str::to_string))
                .collect(),
        };
        let mut lines = vec![
            format!(
                "battle: {}, {fidelity} fidelity, seed {} trial {} battle {}, {novelty_text}{}",
                scenario.name,
                a.seed,
                a.trial,
                a.battle,
                match (&i.instance, flown.outcome.novelty_active) {
                    (Some(_), true) => " (acting)",
                    _ => "",
                }
            ),
            format!(
                "route: {} = {} ({} moves), {} fires {} at {}",
                route.name,
                format_moves(&route.moves),
                route.moves.len(),
                route.shooter,
                route.shots,
                route.target
            ),
        ];
        lines.extend(summary);
        Report { header, map, lines }
    }
}

/// Stage 4: the output folder and its files, each written atomically.
fn write_outputs(dir: &Path, files: &[(&Path, &str)]) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for (path, text) in files {
        crate::atomic::write_bytes(path, text.as_bytes())
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

fn trim(x: f64) -> String {
    let s = format!("{x:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// The outcome in a few lines: the route's target, losses, aborts, then per aircraft.
fn summary_lines(f: &Flown, route: &Route) -> Vec<String> {
    let o = &f.outcome;
    let lay = &f.trace.layout;
    let k = lay.entities.iter().position(|e| e.id == route.target);
    let state = k.and_then(|k| f.trace.last().and_then(|s| s.entities.get(k)));
    let target = match state {
        Some(s) if !s.alive => format!("target {} destroyed", route.target),
        Some(s) => format!("target {} intact (HP {} left)", route.target, s.hp),
        None => format!("target {} not found", route.target),
    };
    let aborts: Vec<String> = o
        .aircraft
        .iter()
        .filter_map(|a| a.abort.map(|r| format!("{} {}", a.id, r.name())))
        .collect();
    let time = match lay.dt_s {
        Some(dt) => format!("{:.1} s", f64::from(o.ticks) * dt),
        None => format!("{} ticks", o.ticks),
    };
    let mut lines = vec![format!(
        "outcome: {target}; aircraft lost {} of {}; aborts: {}; {time}",
        o.losses(),
        o.aircraft.len(),
        if aborts.is_empty() {
            "none".to_string()
        } else {
            aborts.join(", ")
        }
    )];
    if !o.protected_destroyed.is_empty() {
        lines.push(format!(
            "protected entities destroyed: {}",
            o.protected_destroyed.join(", ")
        ));
    }
    let fuel_unit = if lay.dt_s.is_some() { "kg" } else { "ticks" };
    for (i, a) in o.aircraft.iter().enumerate() {
        let fate = match a.fate {
            Fate::Landed => format!("landed at {}", a.final_cell),
            Fate::Destroyed { cell, tick } => match lay.dt_s {
                Some(dt) => format!("lost at {cell}, t = {:.1} s", f64::from(tick) * dt),
                None => format!("lost at {cell}, tick {tick}"),
            },
            Fate::Diverted { cell } => format!("diverted at {cell}"),
        };
        let fuel = f
            .trace
            .last()
            .and_then(|s| s.aircraft.get(i))
            .map_or(0.0, |s| s.fuel);
        lines.push(format!(
            "  {}: {fate}, fuel {} {fuel_unit}, missiles {}",
            a.id,
            trim((fuel * 10.0).round() / 10.0),
            a.missiles
        ));
    }
    lines
}
