//! The report's false-alarm section (issue #15 item 8): HYDRA's alarms in the battles before
//! the novelty is active (every one false), the repairs it made on them, and what those
//! false repairs did to the pre-novelty battles after them, each paired with the
//! baseline's battle of the same key (same fidelity, novelty column, trial and battle: the
//! same draws until the agents' plans differ).
//!
//! Invariants: a pure function of the battle rows, groups in sorted order; counts only
//! (k of n), so no rate is shown without its interval.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use crate::config::experiment::AgentKind;
use crate::results::record::BattleRow;

/// The key pairing a HYDRA battle with the baseline's: fidelity, novelty, trial, battle.
fn key(r: &BattleRow) -> (&str, &str, u32, u32) {
    (r.fidelity.name(), &r.novelty, r.trial, r.battle)
}

#[derive(Default)]
struct Tally {
    battles: u64,
    alarms: u64,
    repairs: u64,
    after: u64,
    plan_differs: u64,
    target: (u64, u64),
    survived: (u64, u64),
}

/// Appends the section for `rows` (nothing when no HYDRA and baseline battles pair up).
pub fn section(o: &mut String, rows: &[BattleRow]) {
    let baseline: BTreeMap<_, &BattleRow> = rows
        .iter()
        .filter(|r| r.agent == AgentKind::Baseline && !r.novelty_active)
        .map(|r| (key(r), r))
        .collect();
    let mut hydra: Vec<&BattleRow> = rows
        .iter()
        .filter(|r| r.agent == AgentKind::Hydra && !r.novelty_active)
        .collect();
    hydra.sort_by_key(|r| key(r));
    let mut by_fidelity: BTreeMap<&str, Tally> = BTreeMap::new();
    let mut repaired_in: Option<(&str, &str, u32)> = None;
    for r in &hydra {
        let campaign = (r.fidelity.name(), r.novelty.as_str(), r.trial);
        let after_repair = repaired_in == Some(campaign);
        let Some(b) = baseline.get(&key(r)) else {
            continue;
        };
        let t = by_fidelity.entry(r.fidelity.name()).or_default();
        t.battles += 1;
        t.alarms += u64::from(r.detected);
        t.repairs += u64::from(r.repaired);
        if after_repair {
            t.after += 1;
            t.plan_differs += u64::from(r.plan_length != b.plan_length);
            t.target.0 += u64::from(r.target_destroyed);
            t.target.1 += u64::from(b.target_destroyed);
            t.survived.0 += u64::from(r.aircraft_survived);
            t.survived.1 += u64::from(b.aircraft_survived);
        }
        if r.repaired {
            repaired_in = Some(campaign);
        }
    }
    if by_fidelity.is_empty() {
        return;
    }
    let _ = writeln!(o, "## False alarms before the novelty\n");
    let _ = writeln!(o, "HYDRA's battles before the novelty is active, each paired with the baseline's battle of the same key: every alarm there is false, and so is every repair. \"After a false repair\": the pre-novelty battles of a campaign that follow its first pre-novelty repair; HYDRA's outcome beside the baseline's in the same battles. Counts (k of n); docs/simulation.md explains the alarms.\n");
    let _ = writeln!(o, "| fidelity | pre-novelty battles | alarms | false repairs | battles after a false repair | plan length differs | target destroyed HYDRA / baseline | all aircraft survived HYDRA / baseline |");
    let _ = writeln!(o, "|---|---:|---:|---:|---:|---:|---:|---:|");
    for (fid, t) in &by_fidelity {
        let _ = writeln!(
            o,
            "| {fid} | {} | {} | {} | {} | {} | {} / {} | {} / {} |",
            t.battles,
            t.alarms,
            t.repairs,
            t.after,
            t.plan_differs,
            t.target.0,
            t.target.1,
            t.survived.0,
            t.survived.1
        );
    }
    let _ = writeln!(o);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(agent: &str, battle: u32, active: bool, repaired: bool, target: bool) -> BattleRow {
        BattleRow {
            novelty_active: active,
            detected: repaired,
            repaired,
            target_destroyed: target,
            aircraft_survived: true,
            plan_length: if repaired || agent == "baseline" {
                31
            } else {
                33
            },
            ..BattleRow::fixture(agent, 0, battle)
        }
    }

    #[test]
    fn counts_the_battles_after_a_false_repair_against_the_baseline() {
        let rows = vec![
            row("baseline", 0, false, false, true),
            row("baseline", 1, false, false, false),
            row("baseline", 2, false, false, true),
            row("baseline", 3, true, false, false),
            row("hydra", 0, false, true, true),
            row("hydra", 1, false, false, true),
            row("hydra", 2, false, false, true),
            row("hydra", 3, true, true, true),
        ];
        let mut o = String::new();
        section(&mut o, &rows);
        assert!(
            o.contains("| high | 3 | 1 | 1 | 2 | 2 | 2 / 1 | 2 / 2 |"),
            "{o}"
        );
    }
}
