//! Memoisation of the agent's pure, costly steps across the battles and campaigns of one
//! `hydra-exp run`: the planner's outcome on a problem, and the expected terminal summary
//! of a mission on a model. Campaigns plan the same problems again and again (the prior on
//! the same survey, the same repaired model in every battle until the next repair) and a
//! repair scores the same candidate models as the repairs of other trials did, so most of
//! these calls have been made before.
//!
//! Invariants:
//! - What is stored is a pure function of its key: the planner is deterministic and
//!   node-limited (a wall-clock limit is an error and is never stored), and an expected
//!   summary depends on the model, the mission, Δt and the domain only. A hit returns the
//!   value the call would have computed, so results never depend on what was memoised, in
//!   which order, or by which thread (`--jobs`).
//! - Each memo is used by one code path only (planning, judging, repair scoring), so a value
//!   is always one that that path computes; the paths' own reuse of groundings stays as it
//!   is.
//! - Keys are SHA-256 digests of everything the value depends on, so an entry costs a few
//!   hundred bytes whatever the model's size; each memo stops taking entries at
//!   [`Memo::CAPACITY`] (a full memo only stops saving time).

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use sha2::{Digest, Sha256};

use super::inconsistency::TerminalSummary;
use super::mission::Mission;
use crate::world::AbortReason;

/// A digest of a memo's key.
pub type Key = [u8; 32];

/// The digest of `parts`, each length-prefixed so that no two part lists collide by
/// concatenation.
pub fn key(parts: &[&[u8]]) -> Key {
    let mut h = Sha256::new();
    for p in parts {
        h.update((p.len() as u64).to_le_bytes());
        h.update(p);
    }
    h.finalize().into()
}

/// What planning a model gave ([`super::stack::BattlePlan`] without the model).
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    /// The mission.
    pub mission: Mission,
    /// `None`, or why the strike was abandoned.
    pub abort_reason: Option<AbortReason>,
    /// Actions of the planner's plan.
    pub plan_length: u32,
    /// Planner expansions.
    pub nodes_expanded: u64,
}

/// One bounded map from key digests to values.
#[derive(Debug)]
struct Table<V> {
    map: Mutex<HashMap<Key, Arc<V>>>,
}

impl<V> Default for Table<V> {
    fn default() -> Self {
        Table {
            map: Mutex::new(HashMap::new()),
        }
    }
}

impl<V> Table<V> {
    /// The value held for `k`, or `compute()`'s, stored unless it is an error or the table
    /// is full. The lock is not held while computing (another thread may compute the same
    /// value meanwhile; both are equal).
    fn get_or<E>(&self, k: Key, compute: impl FnOnce() -> Result<V, E>) -> Result<Arc<V>, E> {
        if let Some(v) = self.map.lock().ok().and_then(|m| m.get(&k).cloned()) {
            return Ok(v);
        }
        let v = Arc::new(compute()?);
        if let Ok(mut m) = self.map.lock() {
            if m.len() < Memo::CAPACITY {
                m.entry(k).or_insert_with(|| v.clone());
            }
        }
        Ok(v)
    }

    fn len(&self) -> usize {
        self.map.lock().map_or(0, |m| m.len())
    }
}

/// The memos one run shares between its agents (behind an [`Arc`]).
#[derive(Debug, Default)]
pub struct Memo {
    plans: Table<Planned>,
    judged: Table<TerminalSummary>,
    scored: Table<TerminalSummary>,
}

/// Which of the agent's steps a summary memo serves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Use {
    /// The expected outcome of the flown model ([`super::stack::Agent::expected`]).
    Judging,
    /// A repair candidate's expected outcome (the repair's reused grounding).
    Scoring,
}

impl Memo {
    /// Most entries per memo.
    pub const CAPACITY: usize = 1 << 20;

    /// A fresh, shared memo.
    pub fn shared() -> Arc<Memo> {
        Arc::new(Memo::default())
    }

    /// The memoised planning result for `k`, or `plan()`'s (stored unless it is an error).
    pub fn planned<E>(
        &self,
        k: Key,
        plan: impl FnOnce() -> Result<Planned, E>,
    ) -> Result<Arc<Planned>, E> {
        self.plans.get_or(k, plan)
    }

    /// The memoised expected summary for `k` in `use_`'s memo, or `expect()`'s.
    pub fn expected<E>(
        &self,
        use_: Use,
        k: Key,
        expect: impl FnOnce() -> Result<TerminalSummary, E>,
    ) -> Result<Arc<TerminalSummary>, E> {
        match use_ {
            Use::Judging => &self.judged,
            Use::Scoring => &self.scored,
        }
        .get_or(k, expect)
    }

    /// Entries held: plans, judged summaries, scored summaries.
    pub fn sizes(&self) -> (usize, usize, usize) {
        (self.plans.len(), self.judged.len(), self.scored.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_is_its_parts_not_their_concatenation() {
        assert_ne!(key(&[b"ab", b"c"]), key(&[b"a", b"bc"]));
        assert_eq!(key(&[b"ab", b"c"]), key(&[b"ab", b"c"]));
    }

    #[test]
    fn a_value_is_computed_once_and_an_error_is_not_stored() {
        let m = Memo::default();
        let k = key(&[b"p"]);
        let mut calls = 0;
        let mut plan = || {
            calls += 1;
            Ok::<_, ()>(Planned {
                mission: Mission::stay_home(),
                abort_reason: Some(AbortReason::NoPlan),
                plan_length: 0,
                nodes_expanded: 7,
            })
        };
        let a = m.planned(k, &mut plan).map(|v| v.nodes_expanded);
        let b = m.planned(k, &mut plan).map(|v| v.nodes_expanded);
        assert_eq!((a, b, calls), (Ok(7), Ok(7), 1));
        let other = key(&[b"q"]);
        assert_eq!(
            m.planned(other, || Err::<Planned, _>("wall clock")),
            Err("wall clock")
        );
        assert_eq!(m.sizes().0, 1);
        let summary = || TerminalSummary {
            aircraft: vec![],
            enemy_hp: vec![1.0],
            protected_destroyed: 0.0,
            neutrals_destroyed: vec![],
            releases: vec![],
        };
        let _ = m.expected(Use::Judging, k, || Ok::<_, ()>(summary()));
        // The two uses never share values.
        let mut scored = 0;
        let _ = m.expected(Use::Scoring, k, || {
            scored += 1;
            Ok::<_, ()>(summary())
        });
        assert_eq!((scored, m.sizes()), (1, (1, 1, 1)));
    }
}
