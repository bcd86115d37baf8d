//! The results grouped as the report and the claims read them: cells (fidelity × novelty ×
//! agent) inside columns (fidelity × novelty), every statistic with its 95 % interval
//! (METRICS.md §2c): a campaign-cluster bootstrap ([`crate::metrics::bootstrap`]) for
//! everything pooled over battles or averaged over campaigns, Wilson for campaign-level
//! rates.
//!
//! Invariants: a pure function of the battle rows and the experiment seed; a column's
//! campaigns are its trials in ascending order, shared by its agents (a trial an agent
//! lacks or failed counts 0 of 0 for it), and one [`Resamples`] per column serves every
//! statistic of both agents, so paired differences resample the same trials.

use std::collections::BTreeMap;

use crate::metrics::bootstrap::Resamples;
use crate::metrics::{paper_rows_aligned, BattleRecord, Campaign, Measure, PaperRows, Rate};
use crate::results::record::BattleRow;

/// One agent's campaigns in a cell: trial → battles in order.
pub type Trials = BTreeMap<u32, Vec<BattleRow>>;

/// (fidelity, novelty, class, agent) → trials.
pub type Cells = BTreeMap<(String, String, String, String), Trials>;

/// Groups battle rows into cells.
pub fn cells(rows: &[BattleRow]) -> Cells {
    let mut c: Cells = BTreeMap::new();
    for r in rows {
        c.entry((
            r.fidelity.name().to_string(),
            r.novelty.clone(),
            r.novelty_class.clone(),
            r.agent.name().to_string(),
        ))
        .or_default()
        .entry(r.trial)
        .or_default()
        .push(r.clone());
    }
    c
}

/// Which interval an [`Estimate`] carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interval {
    /// 95 % Wilson score interval (campaign-level rates).
    Wilson,
    /// 95 % campaign-cluster bootstrap percentile interval.
    Bootstrap,
}

/// A value with its 95 % interval, in the value's unit (percent for rates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The point estimate on all campaigns.
    pub value: f64,
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// The interval's kind.
    pub kind: Interval,
}

impl Estimate {
    /// `73 [64–81]`, the value and bounds with `digits` decimals.
    pub fn short(&self, digits: usize) -> String {
        format!(
            "{:.digits$} [{:.digits$}–{:.digits$}]",
            self.value, self.lo, self.hi
        )
    }
}

/// Campaign `i`'s Table 1 record: what happened at its first detection at or after t_N.
#[derive(Debug, Clone, PartialEq)]
pub struct RepairCampaign {
    /// Accepted repairs at or after t_N.
    pub repairs: f64,
    /// Present when the campaign has a detection at or after t_N with C > 0.
    pub at_detection: Option<AtDetection>,
}

/// The first detection at or after t_N of one campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct AtDetection {
    /// Inconsistency C of the detection battle.
    pub inconsistency: f64,
    /// % reduction of C in that battle re-simulated on the repaired model.
    pub reduction_current: Option<f64>,
    /// % reduction of C in the next battle.
    pub reduction_next: Option<f64>,
    /// Battles from the detection to the first later battle the model explains (C ≤ T);
    /// `None` when no later battle is explained.
    pub battles_to_repair: Option<u32>,
    /// The repair accepted at the detection, if any.
    pub mmos: Option<String>,
}

fn repair_campaign(battles: &[BattleRow]) -> RepairCampaign {
    let t_n = battles.first().and_then(|b| b.t_n).unwrap_or(u32::MAX);
    let repairs = battles
        .iter()
        .filter(|b| b.repaired && b.battle >= t_n)
        .count() as f64;
    let at_detection = battles
        .iter()
        .position(|b| b.battle >= t_n && b.detected)
        .and_then(|i| {
            let b = &battles[i];
            let c = b.inconsistency.filter(|c| *c > 0.0)?;
            Some(AtDetection {
                inconsistency: c,
                reduction_current: b.inconsistency_after_repair.map(|a| 100.0 * (c - a) / c),
                reduction_next: battles
                    .get(i + 1)
                    .and_then(|n| n.inconsistency)
                    .map(|n| 100.0 * (c - n).max(0.0) / c),
                battles_to_repair: battles[i + 1..]
                    .iter()
                    .position(|n| n.inconsistency.is_some() && !n.detected)
                    .map(|k| k as u32 + 1),
                mmos: b.repair_mmos.clone(),
            })
        });
    RepairCampaign {
        repairs,
        at_detection,
    }
}

/// One agent's cell inside its column.
pub struct AgentCell<'a> {
    /// The agent's campaigns.
    pub trials: &'a Trials,
    /// The paper's rows, campaigns in the column's trial order.
    pub rows: PaperRows,
    /// Table 1's records, in the column's trial order (`None`: the agent lacks the trial).
    pub repairs: Vec<Option<RepairCampaign>>,
}

/// A column: one fidelity × one novelty, its agents and its resamples.
pub struct Column<'a> {
    /// The fidelity's name (`medium` or `high`).
    pub fidelity: &'a str,
    /// Novelty label.
    pub novelty: &'a str,
    /// Novelty class.
    pub class: &'a str,
    /// The column's trials, ascending: the bootstrap's campaigns.
    pub trials: Vec<u32>,
    /// agent → cell.
    pub agents: BTreeMap<&'a str, AgentCell<'a>>,
    resamples: Resamples,
}

/// A cell as a column gathers it: (class, agent, trials).
type Member<'a> = (&'a str, &'a str, &'a Trials);

/// Every column of a results set.
pub struct Columns<'a> {
    /// The experiment seed the bootstrap streams derive from.
    pub seed: u64,
    /// (fidelity, novelty) → column, sorted.
    pub by_key: BTreeMap<(&'a str, &'a str), Column<'a>>,
}

impl<'a> Columns<'a> {
    /// Builds the columns of `cells`, resampling each under `seed`.
    pub fn new(cells: &'a Cells, seed: u64) -> Self {
        let mut by_key: BTreeMap<(&str, &str), Column> = BTreeMap::new();
        let mut members: BTreeMap<(&str, &str), Vec<Member>> = BTreeMap::new();
        for ((fid, novelty, class, agent), trials) in cells {
            members.entry((fid, novelty)).or_default().push((
                class.as_str(),
                agent.as_str(),
                trials,
            ));
        }
        for ((fid, novelty), agents) in members {
            let mut trials: Vec<u32> = agents
                .iter()
                .flat_map(|(_, _, t)| t.keys().copied())
                .collect();
            trials.sort_unstable();
            trials.dedup();
            let mut cells = BTreeMap::new();
            for (_, agent, t) in &agents {
                cells.insert(*agent, agent_cell(t, &trials, *agent != "baseline"));
            }
            let resamples = Resamples::new(seed, &format!("{fid}/{novelty}"), trials.len());
            by_key.insert(
                (fid, novelty),
                Column {
                    fidelity: fid,
                    novelty,
                    class: agents[0].0,
                    trials,
                    agents: cells,
                    resamples,
                },
            );
        }
        Columns { seed, by_key }
    }

    /// The columns of one fidelity, in sorted novelty order.
    pub fn of_fidelity<'s>(&'s self, fid: &'s str) -> impl Iterator<Item = &'s Column<'a>> + 's {
        self.by_key.values().filter(move |c| c.fidelity == fid)
    }

    /// The fidelities present, sorted.
    pub fn fidelities(&self) -> Vec<&'a str> {
        let mut v: Vec<&str> = self.by_key.keys().map(|k| k.0).collect();
        v.dedup();
        v
    }

    /// The column that reproduces the paper's column of `class` whose shipped novelty is
    /// `novelty` (see [`super::published::COLUMNS`]): that novelty, else the only novelty
    /// of the class at this fidelity.
    pub fn paper_column(&self, fid: &str, class: &str, novelty: &str) -> Option<&Column<'a>> {
        let of_class: Vec<&Column> = self
            .by_key
            .values()
            .filter(|c| c.fidelity == fid && c.class == class)
            .collect();
        of_class
            .iter()
            .find(|c| c.novelty == novelty)
            .or_else(|| (of_class.len() == 1).then(|| &of_class[0]))
            .copied()
    }
}

fn agent_cell<'a>(trials: &'a Trials, order: &[u32], detector: bool) -> AgentCell<'a> {
    let recs: Vec<Option<(Option<u32>, Vec<BattleRecord>)>> = order
        .iter()
        .map(|t| {
            trials.get(t).map(|b| {
                (
                    b.first().and_then(|x| x.t_n),
                    b.iter().map(BattleRow::metrics_record).collect(),
                )
            })
        })
        .collect();
    let camps: Vec<Option<Campaign>> = recs
        .iter()
        .map(|r| {
            r.as_ref().map(|(t, b)| Campaign {
                t_n: *t,
                battles: b,
                has_detector: detector,
            })
        })
        .collect();
    let rows = paper_rows_aligned(&camps);
    // A campaign that is not scored (a failed battle) is left out of Table 1 as well.
    let repairs = order
        .iter()
        .zip(&rows.per_campaign)
        .map(|(t, scored)| {
            scored.as_ref()?;
            trials.get(t).map(|b| repair_campaign(b))
        })
        .collect();
    AgentCell {
        trials,
        rows,
        repairs,
    }
}

/// The Wilson estimate of a campaign-level rate.
pub fn wilson(r: &Rate) -> Option<Estimate> {
    let (lo, hi) = r.wilson95()?;
    Some(Estimate {
        value: r.percent()?,
        lo,
        hi,
        kind: Interval::Wilson,
    })
}

impl<'a> Column<'a> {
    /// The cell of `agent`.
    pub fn agent(&self, agent: &str) -> Option<&AgentCell<'a>> {
        self.agents.get(agent)
    }

    /// `agent`'s pooled rate of `m` with its interval (Wilson for campaign-level rates,
    /// else the campaign bootstrap); `None` without the agent, without a count, or for
    /// False pos % without a detector.
    pub fn rate(&self, agent: &str, m: Measure) -> Option<(Rate, Estimate)> {
        let cell = self.agent(agent)?;
        let r = cell.rows.rate(m)?;
        if m.campaign_level() {
            return Some((r, wilson(&r)?));
        }
        let (lo, hi) = self.resamples.pooled(&cell.rows.parts(m))?;
        Some((
            r,
            Estimate {
                value: r.percent()?,
                lo,
                hi,
                kind: Interval::Bootstrap,
            },
        ))
    }

    /// The mean of per-campaign values (in the column's trial order) over the campaigns
    /// that have one, with its bootstrap interval.
    pub fn mean(&self, values: &[Option<f64>]) -> Option<Estimate> {
        let (mut s, mut n) = (0.0, 0u32);
        for v in values.iter().flatten() {
            s += v;
            n += 1;
        }
        let (lo, hi) = self.resamples.mean(values)?;
        Some(Estimate {
            value: s / f64::from(n.max(1)),
            lo,
            hi,
            kind: Interval::Bootstrap,
        })
    }

    /// The lower median of per-campaign values with its bootstrap interval.
    pub fn lower_median(&self, values: &[Option<f64>]) -> Option<Estimate> {
        let mut v: Vec<f64> = values.iter().flatten().copied().collect();
        v.sort_by(f64::total_cmp);
        let value = *v.get(v.len().checked_sub(1)? / 2)?;
        let (lo, hi) = self.resamples.lower_median(values)?;
        Some(Estimate {
            value,
            lo,
            hi,
            kind: Interval::Bootstrap,
        })
    }

    /// `a`'s rate of `m` minus `b`'s, in points, on the trials scored for both, with the
    /// paired bootstrap interval.
    pub fn paired_difference(&self, a: &str, b: &str, m: Measure) -> Option<Estimate> {
        let (ca, cb) = (self.agent(a)?, self.agent(b)?);
        ca.rows.rate(m)?;
        cb.rows.rate(m)?;
        // Only trials both agents have scored: a trial one of them failed counts for neither.
        let both: Vec<bool> = ca
            .rows
            .per_campaign
            .iter()
            .zip(&cb.rows.per_campaign)
            .map(|(x, y)| x.is_some() && y.is_some())
            .collect();
        let mask = |parts: Vec<Rate>| -> Vec<Rate> {
            parts
                .into_iter()
                .zip(&both)
                .map(|(r, keep)| if *keep { r } else { Rate::new(0, 0) })
                .collect()
        };
        let (pa, pb) = (mask(ca.rows.parts(m)), mask(cb.rows.parts(m)));
        let sum = |p: &[Rate]| {
            let mut t = Rate::new(0, 0);
            p.iter().for_each(|r| t.add(*r));
            t
        };
        let (lo, hi) = self.resamples.paired_difference(&pa, &pb)?;
        Some(Estimate {
            value: sum(&pa).percent()? - sum(&pb).percent()?,
            lo,
            hi,
            kind: Interval::Bootstrap,
        })
    }

    /// Pre- and post-novelty battles of `agent`'s scored campaigns.
    pub fn battles(&self, agent: &str) -> Option<(u64, u64)> {
        let rows = &self.agent(agent)?.rows;
        Some((
            rows.rate(Measure::TargetDestroyedPre)?.n,
            rows.rate(Measure::TargetDestroyedPost)?.n,
        ))
    }
}

/// Table 1's statistics of one agent's cell, each with its bootstrap interval.
pub struct RepairStats {
    /// Campaigns with a scored detection at or after t_N.
    pub detected: usize,
    /// Mean C at the first detection.
    pub inconsistency: Option<Estimate>,
    /// Mean % reduction in the detection battle.
    pub reduction_current: Option<Estimate>,
    /// Mean % reduction in the next battle.
    pub reduction_next: Option<Estimate>,
    /// Mean battles to repair over the detected campaigns that settle.
    pub battles_to_repair: Option<Estimate>,
    /// Detected campaigns that never settle.
    pub never: usize,
    /// Accepted repairs at or after t_N per campaign.
    pub repairs_per_campaign: Option<Estimate>,
    /// The most frequent repair at the first detection and its count.
    pub top: Option<(String, u32)>,
}

impl Column<'_> {
    /// Table 1's statistics of `agent`.
    pub fn repair_stats(&self, agent: &str) -> Option<RepairStats> {
        let cell = self.agent(agent)?;
        let at = |f: fn(&AtDetection) -> Option<f64>| -> Vec<Option<f64>> {
            cell.repairs
                .iter()
                .map(|r| r.as_ref()?.at_detection.as_ref().and_then(f))
                .collect()
        };
        let mut by_repair: BTreeMap<&str, u32> = BTreeMap::new();
        let mut detected = 0;
        let mut never = 0;
        for d in cell
            .repairs
            .iter()
            .flatten()
            .filter_map(|r| r.at_detection.as_ref())
        {
            detected += 1;
            never += usize::from(d.battles_to_repair.is_none());
            if let Some(m) = &d.mmos {
                *by_repair.entry(m).or_default() += 1;
            }
        }
        let top = by_repair
            .iter()
            .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
            .map(|(m, n)| ((*m).to_string(), *n));
        let repairs: Vec<Option<f64>> = cell
            .repairs
            .iter()
            .map(|r| r.as_ref().map(|r| r.repairs))
            .collect();
        Some(RepairStats {
            detected,
            inconsistency: self.mean(&at(|d| Some(d.inconsistency))),
            reduction_current: self.mean(&at(|d| d.reduction_current)),
            reduction_next: self.mean(&at(|d| d.reduction_next)),
            battles_to_repair: self.mean(&at(|d| d.battles_to_repair.map(f64::from))),
            never,
            repairs_per_campaign: self.mean(&repairs),
            top,
        })
    }

    /// Per campaign (trial order): the battles to repair of a detected campaign, with
    /// "never settles" as +∞ so that it lies above every limit; `None` when not detected.
    pub fn battles_to_repair_or_never(&self, agent: &str) -> Vec<Option<f64>> {
        self.agent(agent).map_or_else(Vec::new, |cell| {
            cell.repairs
                .iter()
                .map(|r| {
                    let d = r.as_ref()?.at_detection.as_ref()?;
                    Some(d.battles_to_repair.map_or(f64::INFINITY, f64::from))
                })
                .collect()
        })
    }

    /// Per campaign (trial order): whether the repair at the first detection changes only
    /// `variable` (`None`: no scored detection).
    pub fn first_repair_is(&self, agent: &str, variable: &str) -> Vec<Option<bool>> {
        self.agent(agent).map_or_else(Vec::new, |cell| {
            cell.repairs
                .iter()
                .map(|r| {
                    let d = r.as_ref()?.at_detection.as_ref()?;
                    Some(d.mmos.as_ref().is_some_and(|m| {
                        m.split("; ")
                            .all(|mmo| mmo.split_whitespace().next() == Some(variable))
                    }))
                })
                .collect()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::experiment::AgentKind;
    use crate::results::record::Status;

    fn campaign(agent: &str, trial: u32, target_post: bool) -> Vec<BattleRow> {
        (0..4)
            .map(|battle| {
                let flag = agent == "hydra" && battle == 2;
                BattleRow {
                    detected: flag,
                    inconsistency: Some(if flag { 20.0 } else { 0.0 }),
                    target_destroyed: battle < 2 || target_post,
                    aircraft_survived: true,
                    ..BattleRow::fixture(agent, trial, battle)
                }
            })
            .collect()
    }

    /// A failed campaign is counted as failed and left out of every statistic, Table 1's
    /// included; a trial an agent lacks is neither scored nor failed; a paired difference
    /// uses only the trials both agents have scored.
    #[test]
    fn failed_and_absent_campaigns_are_kept_apart() {
        let mut rows = Vec::new();
        for t in 0..4 {
            rows.extend(campaign("hydra", t, true));
            if t != 3 {
                rows.extend(campaign("baseline", t, false));
            }
        }
        // HYDRA's trial 1 fails in its last battle.
        for r in rows
            .iter_mut()
            .filter(|r| r.agent == AgentKind::Hydra && r.trial == 1 && r.battle == 3)
        {
            r.status = Status::Failed;
        }
        let cells = cells(&rows);
        let cols = Columns::new(&cells, 3);
        let c = &cols.by_key[&("high", "sam_range")];
        assert_eq!(c.trials, [0, 1, 2, 3]);
        let (h, b) = (
            c.agent("hydra").expect("hydra"),
            c.agent("baseline").expect("baseline"),
        );
        assert_eq!((h.rows.campaigns, h.rows.failed_campaigns), (3, 1));
        assert_eq!((b.rows.campaigns, b.rows.failed_campaigns), (3, 0));
        assert!(h.repairs[1].is_none() && h.repairs[0].is_some());
        assert_eq!(c.repair_stats("hydra").map(|s| s.detected), Some(3));
        assert_eq!(h.rows.m2_1(), Rate::new(0, 3));
        // Both scored: trials 0 and 2. HYDRA 100 % post-novelty targets, baseline 0 %.
        let d = c
            .paired_difference("hydra", "baseline", Measure::TargetDestroyedPost)
            .expect("a difference");
        assert_eq!((d.value, d.lo, d.hi), (100.0, 100.0, 100.0));
    }
}
