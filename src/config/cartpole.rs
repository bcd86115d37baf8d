//! The CartPole plug-in's domain folder (`domains/<name>/` with `plugin: cartpole`): its
//! manifest, with the controller's settings and an optional external simulator, and the
//! checks of its MMOs (one per constant of the model) and presets.
//!
//! Invariant: plain data and checks; the typed values go to `crate::domains::cartpole`,
//! which never reads YAML itself except its compiled-in shipped presets.

use serde::{Deserialize, Serialize};

use super::diag::KeyPath;
use super::domain::{FidelityFiles, Mmo, MmoKind};
use super::validate::Checker;
use crate::domains::cartpole::env::Constant;
use crate::domains::cartpole::preset::Preset;
use crate::domains::Plugin;

/// `domain.yaml` of a CartPole folder. Paths are relative to the folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CartPoleManifest {
    /// The domain's name.
    pub name: String,
    /// Always `cartpole`.
    pub plugin: Plugin,
    /// The PDDL+ domain the controller plans with.
    pub pddl: String,
    /// The MMO set repair searches over: one numeric MMO per model constant.
    pub mmo: String,
    /// The preset files per fidelity (the built-in simulator's constants).
    pub fidelity: FidelityFiles,
    /// The agent's prior model: the six constants it plans with before any repair (the
    /// hand-written model's numbers, not read from a preset: the high preset's friction,
    /// for one, is what the model leaves out).
    #[serde(with = "crate::domains::cartpole::preset::PhysicsDef")]
    pub prior: crate::domains::cartpole::dynamics::Physics,
    /// The receding-horizon controller.
    #[serde(default)]
    pub control: ControlSettings,
    /// An external simulator instead of the built-in one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulator: Option<SimulatorCommand>,
}

/// How the agent turns its model into pushes: plan every `replan_every` steps over
/// `horizon_steps` steps, each plan call limited to `node_limit` expanded nodes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSettings {
    /// Steps each plan looks ahead.
    #[serde(default = "default_horizon")]
    pub horizon_steps: u32,
    /// Steps between plan calls.
    #[serde(default = "default_replan")]
    pub replan_every: u32,
    /// Nodes one plan call may expand (a count, never seconds: runs are deterministic).
    #[serde(default = "default_nodes")]
    pub node_limit: u64,
    /// The actuation delay the agent assumes per preset, in steps: it plans from the state
    /// its model predicts after the pushes already commanded, and scores and repairs under
    /// that delay (the agent's model of its own actuator, like a domain file per platform).
    #[serde(default)]
    pub assumed_delay_steps: DelaySteps,
}

/// Steps of assumed actuation delay per fidelity (default 0 for both).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DelaySteps {
    /// On the medium preset.
    #[serde(default)]
    pub medium: u32,
    /// On the high preset.
    #[serde(default)]
    pub high: u32,
}

fn default_horizon() -> u32 {
    20
}
fn default_replan() -> u32 {
    5
}
fn default_nodes() -> u64 {
    5_000
}

impl Default for ControlSettings {
    fn default() -> Self {
        ControlSettings {
            horizon_steps: default_horizon(),
            replan_every: default_replan(),
            node_limit: default_nodes(),
            assumed_delay_steps: DelaySteps::default(),
        }
    }
}

/// An external simulator: a command speaking JSON lines over stdio (docs/domains.md). It
/// runs in hydra-exp's working directory; in `command`, `{dir}` becomes the domain folder's
/// path, `{fidelity}` the run's fidelity name and `{preset}` the path of its preset file,
/// so one command serves both presets wherever the folder is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulatorCommand {
    /// The program and its arguments.
    pub command: Vec<String>,
    /// How long one reply may take, ms; the first request's also covers start-up.
    #[serde(default = "default_timeout")]
    pub timeout_ms: u64,
}

fn default_timeout() -> u64 {
    2_000
}

impl SimulatorCommand {
    /// The command for one run, with `{dir}`, `{fidelity}` and `{preset}` substituted.
    pub fn for_run(&self, dir: &str, fidelity: &str, preset: &str) -> Vec<String> {
        self.command
            .iter()
            .map(|a| {
                a.replace("{dir}", dir)
                    .replace("{fidelity}", fidelity)
                    .replace("{preset}", preset)
            })
            .collect()
    }
}

/// Checks a CartPole manifest beyond its shape.
pub fn check_manifest(c: &mut Checker, m: &CartPoleManifest) {
    let ctl = KeyPath::root().key("control");
    if m.control.horizon_steps == 0 {
        c.err(
            &ctl.key("horizon_steps"),
            "a horizon of 0 steps",
            "at least 1 step",
        );
    }
    if m.control.replan_every == 0 {
        c.err(
            &ctl.key("replan_every"),
            "replanning every 0 steps",
            "at least 1 step",
        );
    } else if m.control.replan_every > m.control.horizon_steps {
        c.err(
            &ctl.key("replan_every"),
            format!(
                "replanning every {} steps with plans of {} steps: the plan runs out first",
                m.control.replan_every, m.control.horizon_steps
            ),
            "replan_every ≤ horizon_steps",
        );
    }
    let prior = KeyPath::root().key("prior");
    let p = &m.prior;
    for (key, v, strict) in [
        ("gravity", p.gravity, false),
        ("masscart", p.masscart, true),
        ("masspole", p.masspole, true),
        ("length", p.length, true),
        ("force_mag", p.force_mag, true),
        ("friction", p.friction, false),
    ] {
        if !(v.is_finite() && if strict { v > 0.0 } else { v >= 0.0 }) {
            c.err(
                &prior.key(key),
                format!("{v} is out of range"),
                if strict {
                    "a finite number > 0"
                } else {
                    "a finite number ≥ 0"
                },
            );
        }
    }
    if m.control.node_limit == 0 {
        c.err(
            &ctl.key("node_limit"),
            "a node limit of 0",
            "at least 1 node",
        );
    }
    if let Some(s) = &m.simulator {
        let p = KeyPath::root().key("simulator");
        if s.command.is_empty() || s.command[0].trim().is_empty() {
            c.err(&p.key("command"), "no program to run", "[program, args...]");
        }
        if s.timeout_ms == 0 {
            c.err(&p.key("timeout_ms"), "a timeout of 0 ms", "at least 1 ms");
        }
    }
}

/// Checks a CartPole MMO (beyond `validate::check_mmos`' shared checks of ids, steps and
/// bounds): numeric, over one of the model's constants, with no entity
/// class (there is one cart and one pole).
pub fn check_mmo(c: &mut Checker, p: &KeyPath, m: &Mmo) {
    if m.kind != MmoKind::Numeric {
        c.err(
            &p.key("kind"),
            "CartPole's MMOs change a constant of the model",
            "kind: numeric",
        );
    }
    if m.applies_to.is_some() {
        c.err(
            &p.key("applies_to"),
            "`applies_to` does not apply to a CartPole MMO (one cart, one pole)",
            "no `applies_to`",
        );
    }
    if let Some(v) = &m.variable {
        if Constant::parse(v).is_none() {
            let names: Vec<&str> = Constant::ALL.iter().map(|k| k.name()).collect();
            let help = crate::diagnostic::did_you_mean(v, names.iter().copied())
                .map(|s| format!("did you mean `{s}`?"));
            c.err_hint(
                &p.key("variable"),
                format!("`{v}` is not a constant of the model"),
                format!("one of {}", names.join(", ")),
                help,
            );
        }
    }
    if let (Some(d), Some(b)) = (m.delta, m.bounds) {
        if d.is_finite() && b.min.is_finite() && b.max.is_finite() && d.abs() > b.max - b.min {
            c.err(
                &p.key("delta"),
                format!(
                    "a step of {d} is wider than the bounds [{}, {}]",
                    b.min, b.max
                ),
                "|delta| ≤ max − min",
            );
        }
    }
}

/// Checks a preset's values: every constant finite and in range (the preset's own rules,
/// reported at their keys).
pub fn check_preset(c: &mut Checker, p: &Preset, fidelity: Option<&str>) {
    for problem in p.problems() {
        let path = KeyPath::parse_dotted(&problem.key).unwrap_or_else(KeyPath::root);
        c.err(
            &path,
            format!("{} is out of range", problem.value),
            problem.expected,
        );
    }
    if let Some(f) = fidelity {
        if p.fidelity.name() != f {
            c.err(
                &KeyPath::root().key("fidelity"),
                format!(
                    "the `{f}` preset file says `fidelity: {}`",
                    p.fidelity.name()
                ),
                format!("fidelity: {f}"),
            );
        }
    }
}

/// How a CartPole novelty changes its constant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChangeKind {
    /// Multiplies the preset's value by the strength (`param: factor`).
    Scale,
    /// Replaces the preset's value by the strength (`param: value`), for a constant whose
    /// prior is 0 (friction).
    Set,
}

impl ChangeKind {
    /// The strength parameter this change takes.
    pub fn param(self) -> &'static str {
        match self {
            ChangeKind::Scale => "factor",
            ChangeKind::Set => "value",
        }
    }
}

/// A CartPole novelty file (`plugin: cartpole` in novelties/*.yaml): one constant of the
/// simulator changes from the onset episode on, by a strength drawn per trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CartPoleNoveltyFile {
    /// Always `cartpole`: the plug-in whose simulator the novelty changes.
    pub plugin: Plugin,
    /// Label in run lists and reports; default: the file's stem.
    #[serde(default)]
    pub name: Option<String>,
    /// The SAIL-ON class, for reports.
    pub class: crate::world::NoveltyClass,
    /// The constant that changes.
    pub constant: String,
    /// How it changes.
    pub change: ChangeKind,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Onset distribution: the first novel episode t_N ~ U{min..=max}.
    #[serde(default)]
    pub onset: super::experiment::Onset,
    /// Strength distribution x ~ TN(mean, sd, min, max) (or `fixed`).
    pub strength: super::novelty::Strength,
    /// Discrete levels drawn uniformly instead of the truncated normal (SAIL-ON's pole
    /// lengths); each within the strength's [min, max].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub levels: Option<Vec<f64>>,
}

/// A CartPole novelty, typed and checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CartPoleNovelty {
    /// Label.
    pub name: String,
    /// The SAIL-ON class.
    pub class: crate::world::NoveltyClass,
    /// The constant that changes.
    #[serde(serialize_with = "constant_name")]
    pub constant: Constant,
    /// How.
    pub change: ChangeKind,
    /// Onset distribution (episodes).
    pub onset: super::experiment::Onset,
    /// Strength distribution.
    pub strength: super::novelty::Strength,
    /// Discrete levels instead of the distribution.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub levels: Option<Vec<f64>>,
}

fn constant_name<S: serde::Serializer>(c: &Constant, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(c.name())
}

/// Checks a CartPole novelty file and types it; `None` when it has errors (in `c`).
pub fn check_novelty(
    c: &mut Checker,
    f: &CartPoleNoveltyFile,
    default_name: Option<String>,
) -> Option<CartPoleNovelty> {
    let before = c.diags.len();
    let names: Vec<&str> = Constant::ALL.iter().map(|k| k.name()).collect();
    let constant = Constant::parse(&f.constant);
    if constant.is_none() {
        let help = crate::diagnostic::did_you_mean(&f.constant, names.iter().copied())
            .map(|s| format!("did you mean `{s}`?"));
        c.err_hint(
            &KeyPath::root().key("constant"),
            format!("`{}` is not a constant of CartPole", f.constant),
            format!("one of {}", names.join(", ")),
            help,
        );
    }
    let variant = format!("{} ({})", f.constant, f.change.param());
    super::validate::check_strength(c, &f.strength, &variant, f.change.param());
    super::validate::check_onset_order(c, f.onset);
    let s = &f.strength;
    if f.change == ChangeKind::Scale && s.min <= 0.0 {
        c.err(
            &KeyPath::root().key("strength").key("min"),
            format!("a factor of {} or less leaves no physics", s.min),
            "factors > 0",
        );
    }
    if let Some(levels) = &f.levels {
        if levels.is_empty() {
            c.err(
                &KeyPath::root().key("levels"),
                "no levels",
                "at least one level",
            );
        }
        for (i, &x) in levels.iter().enumerate() {
            if !s.admits(x) {
                c.err(
                    &KeyPath::root().key("levels").index(i),
                    format!("level {x} is outside the strength's [{}, {}]", s.min, s.max),
                    "min ≤ level ≤ max",
                );
            }
        }
    }
    if f.plugin != Plugin::Cartpole {
        c.err(
            &KeyPath::root().key("plugin"),
            "a CartPole novelty file belongs to the cartpole plug-in",
            "plugin: cartpole",
        );
    }
    if c.diags.len() > before {
        return None;
    }
    Some(CartPoleNovelty {
        name: f
            .name
            .clone()
            .or(default_name)
            .unwrap_or_else(|| f.constant.clone()),
        class: f.class,
        constant: constant?,
        change: f.change,
        onset: f.onset,
        strength: f.strength.clone(),
        levels: f.levels.clone(),
    })
}
