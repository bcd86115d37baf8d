//! The domains HYDRA runs on, one folder of Rust each, and the protocol of an external
//! simulator a user brings ([`external`]). A domain folder under domains/ names its
//! plug-in in domain.yaml (`plugin:`, a [`Plugin`]); `config` reads the folder's files by
//! that plug-in's schemas and `validate` checks them as that plug-in's.
//!
//! Invariant: a domain folder knows its own physics, presets, PDDL+ problems and
//! observations; it does not read experiment or novelty YAML (`config` hands it typed
//! values) and writes no results.

use serde::{Deserialize, Serialize};

pub mod cartpole;
pub mod external;
pub mod military;
pub mod planning;

/// The plug-in a domain folder belongs to: which Rust code reads its files and runs it.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Plugin {
    /// The paper's battlefield: two F-35s and a drone against a defended target
    /// (src/sim, src/agent). The default: a domain.yaml without `plugin:` is
    /// the military domain's (every domain folder written before plug-ins existed).
    #[default]
    Military,
    /// A pole balanced on a cart ([`cartpole`]).
    Cartpole,
}

impl Plugin {
    /// Every plug-in.
    pub const ALL: [Plugin; 2] = [Plugin::Military, Plugin::Cartpole];

    /// The name used in domain.yaml, run lists and reports.
    pub fn name(self) -> &'static str {
        match self {
            Plugin::Military => "military",
            Plugin::Cartpole => "cartpole",
        }
    }

    /// The plug-in of a name, if it is one.
    pub fn parse(name: &str) -> Option<Plugin> {
        Plugin::ALL.into_iter().find(|p| p.name() == name)
    }
}
