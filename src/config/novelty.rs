//! Novelty file schema (`novelties/<variant>.yaml`; ../shared/SIMULATION.md §5): class,
//! variant, onset range, what it changes (`params`, typed per variant) and the strength
//! distribution (truncated normal).
//!
//! Invariant: this is the description of a novelty for the *runner and simulator*; the
//! agent never receives it.

use serde::{Deserialize, Serialize};

pub use crate::world::novelty::{
    AdvancedFighterParams, CommShrinkParams, CorridorZoneParams, IndexRange, NoFireEntityParams,
    Novelty, NoveltyParams, PatrolShiftParams, RangeF, SamMobileParams, SamRangeParams,
    TargetParams,
};
pub use crate::world::settings::{Onset, Strength};
use crate::world::{NoveltyClass, NoveltyVariant};

/// A novelty file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoveltyFile {
    /// Label in run lists and reports; default: the file's stem, or the variant.
    #[serde(default)]
    pub name: Option<String>,
    /// Class.
    pub class: NoveltyClass,
    /// Variant.
    pub variant: NoveltyVariant,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Onset distribution t_N ~ U{min..=max}.
    #[serde(default)]
    pub onset: Onset,
    /// Strength distribution.
    pub strength: Strength,
    /// What it changes; typed per variant, see [`NoveltyParams`].
    #[serde(default)]
    pub params: yaml_serde::Value,
}
