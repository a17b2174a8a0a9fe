//! The run summary: per planned CF, the time spent in it, the CFs achieved, the RMS wrench
//! tracking error projected in `W`, the deepest penetration; and the Table 1-like text form.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::planned::PlannedCf;
use super::settle::SettleTracker;
use super::telemetry::TelemetryRecord;

/// One planned CF of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CfReport {
    /// Index of the planned CF.
    pub cf_index: usize,
    /// Its label.
    pub label: String,
    /// `dim W`.
    pub dim_wrench: usize,
    /// `dim T`.
    pub dim_twist: usize,
    /// Simulated time the executor spent on its setpoints (s), holds included.
    pub time_in_cf: f64,
    /// Each CF recognised during it, with the fraction of recognitions.
    pub achieved: Vec<(String, f64)>,
    /// Whether the planned CF was recognised at some tick.
    pub reached: bool,
    /// Fraction of recognitions that matched the planned CF.
    pub match_fraction: f64,
    /// RMS of the force part of `P_W (w_d − w_m)` over the whole CF (N).
    pub rms_force_error_w: f64,
    /// RMS of the torque part (N·m).
    pub rms_torque_error_w: f64,
    /// The same after settling (ticks later than `settle_time` after the CF was entered).
    pub rms_force_error_w_settled: f64,
    /// Torque part after settling (N·m).
    pub rms_torque_error_w_settled: f64,
    /// Deepest penetration (m).
    pub max_penetration: f64,
    /// Simulated time a guarded transition held its setpoint (s), if it did.
    pub guard_hold: Option<f64>,
    /// Whether the guard gave up (timeout) before the CF was recognised.
    pub guard_timed_out: bool,
    /// Simulated time the stream's settle condition held the CF's last setpoint (s), if it did.
    #[serde(default)]
    pub settle_hold: Option<f64>,
    /// Whether the settle hold gave up (its `max_wait_s`) before the wrench had settled.
    #[serde(default)]
    pub settle_timed_out: bool,
    /// Of the CF's ticks later than [`ACCEPTANCE_WINDOW`] after the planned CF was first
    /// recognised at the simulated pose, the fraction at which it was recognised (0 when it
    /// never was; the recognition is the geometric classification of the simulated object
    /// pose, the simulator's ground truth).
    #[serde(default)]
    pub match_after_settle: f64,
    /// Over the same ticks, `rms |P_W (w_d − w_m)| / rms |w_d|` (6-vectors in N and N·m at
    /// the reference point; 0 when both vanish, `null` when it cannot be formed).
    #[serde(default)]
    pub rms_wrench_error_rel: f64,
    /// The number of those ticks.
    #[serde(default)]
    pub ticks_after_settle: u64,
}

/// The settling window (s) the acceptance figures [`CfReport::match_after_settle`] and
/// [`CfReport::rms_wrench_error_rel`] leave out after a CF's contact is first recognised.
pub const ACCEPTANCE_WINDOW: f64 = 0.3;

/// How long (s, simulated) a CF must be recognised without interruption, from its first to its
/// latest recognition, to enter [`RunSummary::achieved_sequence`]. Recognition runs every tick by
/// default ([`ExecutorConfig::recognise_every`](super::ExecutorConfig::recognise_every)), so at
/// 100 Hz this is six recognitions in a row.
pub const MIN_CF_DWELL: f64 = 0.05;

/// The whole run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Per planned CF, in path order (only CFs the stream reached).
    pub cfs: Vec<CfReport>,
    /// Control ticks run.
    pub ticks: u64,
    /// Simulated time (s).
    pub sim_time: f64,
    /// Wall-clock time of the loop (s).
    pub wall_time: f64,
    /// Ticks with the arm stopped (watchdog or lost connection).
    pub stopped_ticks: u64,
    /// Ticks with a guarded hold.
    pub guarded_ticks: u64,
    /// The sequence of distinct CFs recognised (consecutive repeats merged), each counted once
    /// it has been recognised without interruption for [`MIN_CF_DWELL`]: a contact that
    /// flickers (a vertex of an edge touching a moment before the whole edge) is a transient,
    /// listed in `transients` instead.
    pub achieved_sequence: Vec<String>,
    /// CFs recognised for less than [`MIN_CF_DWELL`] in a row, with the simulated time they
    /// were first seen.
    #[serde(default)]
    pub transients: Vec<(String, f64)>,
    /// Whether `achieved_sequence` is the planned CF sequence, CF for CF (`false` when the
    /// planned CFs are not known as formations, e.g. free-text labels).
    #[serde(default)]
    pub sequence_as_planned: bool,
    /// Deepest penetration over the run (m).
    pub max_penetration: f64,
    /// Largest measured force (N).
    pub max_force: f64,
    /// Whether every planned CF was reached.
    pub all_reached: bool,
    /// How the CF recognised from the measurements ([`super::feedback`]) compared with the CF
    /// at the simulated true pose; `None` when the planned CFs are not formations.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recognition: Option<super::feedback::RecognitionReport>,
    /// Whether the goal CF (the last planned one) was reached: recognised at the true pose
    /// while the stream was on it.
    #[serde(default)]
    pub goal_reached: bool,
    /// The fixed model's offset estimated from the recognised CFs' contact data
    /// ([`super::feedback`]); `None` without contact samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimated_fixed_offset: Option<super::feedback::EstimatedOffset>,
    /// The replans of the run, in order ([`super::replan`]).
    #[serde(default)]
    pub replans: Vec<super::replan::ReplanEvent>,
}

#[derive(Debug, Default)]
struct Acc {
    time: f64,
    entered: Option<f64>,
    /// When the transient ended (see [`ReportBuilder::record`]).
    settled_at: Option<f64>,
    /// The current run of ticks under the tolerance: its sums, and since when.
    run: (f64, f64, u64),
    dwell: SettleTracker,
    /// The end of the last guarded hold that was still waiting for its contact.
    quiet_since: f64,
    achieved: BTreeMap<String, u64>,
    recognitions: u64,
    matches: u64,
    sf: f64,
    st: f64,
    n: u64,
    sf_s: f64,
    st_s: f64,
    n_s: u64,
    pen: f64,
    guard_hold: Option<f64>,
    guard_timed_out: bool,
    settle_hold: Option<f64>,
    settle_timed_out: bool,
    /// When the planned CF was first recognised.
    first_match: Option<f64>,
    /// After the acceptance window: ticks, matching ticks, Σ|e_w|², Σ|w_d|².
    after: (u64, u64, f64, f64),
}

/// Accumulates the records of a run.
#[derive(Debug)]
pub(crate) struct ReportBuilder {
    planned: Vec<PlannedCf>,
    settle: f64,
    tolerance: f64,
    order: Vec<usize>,
    acc: BTreeMap<usize, Acc>,
    ticks: u64,
    sim_time: f64,
    stopped: u64,
    guarded: u64,
    sequence: Vec<String>,
    /// The CF recognised last, whether it has dwelt long enough, and when it was first seen.
    candidate: Option<(String, bool, f64)>,
    transients: Vec<(String, f64)>,
    max_pen: f64,
    max_force: f64,
    /// Guarded holds that timed out so far (a replan trigger).
    guard_timeouts: u64,
    /// The first planned CF of the plan followed last (0 without replans).
    plan_start: usize,
}

impl ReportBuilder {
    /// A report for `planned`; `settle` (s) and `tolerance` (N) define when a CF's transient
    /// ends (see [`record`](Self::record)).
    pub(crate) fn new(planned: &[PlannedCf], settle: f64, tolerance: f64) -> Self {
        Self {
            planned: planned.to_vec(),
            settle,
            tolerance,
            order: Vec::new(),
            acc: BTreeMap::new(),
            ticks: 0,
            sim_time: 0.0,
            stopped: 0,
            guarded: 0,
            sequence: Vec::new(),
            candidate: None,
            transients: Vec::new(),
            max_pen: 0.0,
            max_force: 0.0,
            guard_timeouts: 0,
            plan_start: 0,
        }
    }

    /// Guarded holds that timed out so far.
    pub(crate) fn guard_timeouts(&self) -> u64 {
        self.guard_timeouts
    }

    /// Takes a new plan: `planned` is the run's CFs of every plan, the new one's from `from`
    /// on; "all reached" is then about the new plan's CFs, and its last CF is the goal.
    pub(crate) fn extend_plan(&mut self, planned: &[PlannedCf], from: usize) {
        self.planned = planned.to_vec();
        self.plan_start = from;
    }

    fn acc(&mut self, cf: usize) -> &mut Acc {
        if !self.acc.contains_key(&cf) {
            self.order.push(cf);
        }
        self.acc.entry(cf).or_default()
    }

    pub(crate) fn record(&mut self, r: &TelemetryRecord, dt: f64) {
        self.ticks += 1;
        self.sim_time = r.t;
        self.stopped += u64::from(r.stopped);
        self.guarded += u64::from(r.guarded);
        self.max_pen = self.max_pen.max(r.penetration);
        self.max_force = self.max_force.max(r.wrench.force.norm());
        if let Some(a) = r.achieved_cf.as_ref().map(|a| &a.label) {
            match &mut self.candidate {
                Some((c, dwelt, since)) if c == a => {
                    *dwelt |= r.t - *since >= MIN_CF_DWELL - 1e-9;
                }
                _ => {
                    if let Some((c, false, t)) = self.candidate.take() {
                        self.transients.push((c, t));
                    }
                    self.candidate = Some((a.clone(), false, r.t));
                }
            }
            if let Some((c, true, _)) = &self.candidate
                && self.sequence.last() != Some(c)
            {
                self.sequence.push(c.clone());
            }
        }
        let (settle, tolerance) = (self.settle, self.tolerance);
        let acc = self.acc(r.planned_index());
        acc.time += dt;
        let entered = *acc.entered.get_or_insert(r.t);
        let ef = r.wrench_error_in_w.force.norm_squared();
        let et = r.wrench_error_in_w.torque.norm_squared();
        acc.sf += ef;
        acc.st += et;
        acc.n += 1;
        // The transient ends once the force error has stayed under the tolerance for
        // SETTLED_DWELL (those ticks count as settled), or `settle` s after the CF was entered
        // and the last guarded hold let go (an approach under force control starts its own
        // transient when the contact is made), whichever comes first.
        if r.guarded && r.achieved_matches != Some(true) {
            acc.quiet_since = r.t;
        }
        let start = acc.quiet_since.max(entered);
        if acc.settled_at.is_none() {
            let under = ef.sqrt() < tolerance;
            acc.dwell.observe(r.t, under);
            if under {
                acc.run.0 += ef;
                acc.run.1 += et;
                acc.run.2 += 1;
                if acc.dwell.settled(r.t, super::settle::SETTLED_DWELL) || r.t - start >= settle {
                    acc.settled_at = Some(r.t);
                    acc.sf_s += acc.run.0;
                    acc.st_s += acc.run.1;
                    acc.n_s += acc.run.2;
                }
            } else {
                acc.run = (0.0, 0.0, 0);
                if r.t - start >= settle {
                    acc.settled_at = Some(r.t);
                    acc.sf_s += ef;
                    acc.st_s += et;
                    acc.n_s += 1;
                }
            }
        } else {
            acc.sf_s += ef;
            acc.st_s += et;
            acc.n_s += 1;
        }
        acc.pen = acc.pen.max(r.penetration);
        if r.achieved_matches == Some(true) {
            acc.first_match.get_or_insert(r.t);
        }
        if let (Some(first), Some(m)) = (acc.first_match, r.achieved_matches)
            && r.t - first >= ACCEPTANCE_WINDOW - 1e-9
        {
            acc.after.0 += 1;
            acc.after.1 += u64::from(m);
            acc.after.2 += r.wrench_error_in_w.to_vector().norm_squared();
            acc.after.3 += r.desired_wrench.to_vector().norm_squared();
        }
        if let Some(a) = &r.achieved_cf {
            *acc.achieved.entry(a.label.clone()).or_default() += 1;
            acc.recognitions += 1;
            acc.matches += u64::from(r.achieved_matches == Some(true));
        }
    }

    pub(crate) fn guard_held(&mut self, cf: usize, hold: f64) {
        self.acc(cf).guard_hold = Some(hold);
    }

    pub(crate) fn guard_timeout(&mut self, cf: usize, hold: f64) {
        let a = self.acc(cf);
        a.guard_hold = Some(hold);
        a.guard_timed_out = true;
        self.guard_timeouts += 1;
    }

    pub(crate) fn settle_held(&mut self, cf: usize, hold: f64) {
        self.acc(cf).settle_hold = Some(hold);
    }

    pub(crate) fn settle_timeout(&mut self, cf: usize, hold: f64) {
        let a = self.acc(cf);
        a.settle_hold = Some(hold);
        a.settle_timed_out = true;
    }

    pub(crate) fn finish(self, wall_time: f64) -> RunSummary {
        let rms = |s: f64, n: u64| {
            if n == 0 {
                f64::NAN
            } else {
                (s / n as f64).sqrt()
            }
        };
        let cfs: Vec<CfReport> = self
            .order
            .iter()
            .map(|&i| {
                let a = &self.acc[&i];
                let p = self.planned.get(i);
                let total = a.recognitions.max(1) as f64;
                CfReport {
                    cf_index: i,
                    label: p.map_or_else(|| format!("CF{}", i + 1), |p| p.label.clone()),
                    dim_wrench: p.map_or(0, |p| p.dim_wrench),
                    dim_twist: p.map_or(0, |p| p.dim_twist),
                    time_in_cf: a.time,
                    achieved: a
                        .achieved
                        .iter()
                        .map(|(k, v)| (k.clone(), *v as f64 / total))
                        .collect(),
                    reached: a.matches > 0,
                    match_fraction: a.matches as f64 / total,
                    rms_force_error_w: rms(a.sf, a.n),
                    rms_torque_error_w: rms(a.st, a.n),
                    rms_force_error_w_settled: rms(a.sf_s, a.n_s),
                    rms_torque_error_w_settled: rms(a.st_s, a.n_s),
                    max_penetration: a.pen,
                    guard_hold: a.guard_hold,
                    guard_timed_out: a.guard_timed_out,
                    settle_hold: a.settle_hold,
                    settle_timed_out: a.settle_timed_out,
                    match_after_settle: if a.after.0 == 0 {
                        0.0
                    } else {
                        a.after.1 as f64 / a.after.0 as f64
                    },
                    rms_wrench_error_rel: if a.after.2 == 0.0 {
                        0.0
                    } else {
                        (a.after.2 / a.after.3).sqrt()
                    },
                    ticks_after_settle: a.after.0,
                }
            })
            .collect();
        // The start CF (the first setpoint, which places the object) may have no tick of its own.
        // After a replan, the CFs of the plan followed last (the new start CF is where the
        // run already is).
        let start = self.plan_start;
        let all_reached = cfs
            .iter()
            .filter(|c| c.cf_index >= start)
            .all(|c| c.reached)
            && (start..self.planned.len())
                .all(|i| i == start || cfs.iter().any(|c| c.cf_index == i));
        let sequence = self.sequence;
        let mut transients = self.transients;
        if let Some((c, false, t)) = self.candidate
            && sequence.last() != Some(&c)
        {
            transients.push((c, t));
        }
        let planned_labels: Option<Vec<String>> = self
            .planned
            .iter()
            .map(|p| p.formation.as_ref().map(|_| p.label.clone()))
            .collect();
        let sequence_as_planned = planned_labels.is_some_and(|p| !p.is_empty() && p == sequence);
        let goal_reached = self
            .planned
            .len()
            .checked_sub(1)
            .is_some_and(|goal| cfs.iter().any(|c| c.cf_index == goal && c.reached));
        RunSummary {
            transients,
            sequence_as_planned,
            cfs,
            ticks: self.ticks,
            sim_time: self.sim_time,
            wall_time,
            stopped_ticks: self.stopped,
            guarded_ticks: self.guarded,
            achieved_sequence: sequence,
            max_penetration: self.max_pen,
            max_force: self.max_force,
            all_reached,
            goal_reached,
            recognition: None,
            estimated_fixed_offset: None,
            replans: Vec::new(),
        }
    }
}

/// The one line under [`RunSummary::table`]'s header that says what its columns hold.
pub const TABLE_LEGEND: &str = "legend: dimW/dimT dim W / dim T; time[s] time in the CF; match% ticks whose true CF \
     is the planned one; rmsF[N]/rmsT[Nm] RMS force/torque error in W; rmsF_s/rmsT_s the same \
     after the 0.3 s settling window; pen[mm] deepest penetration; match_s/errW_s match% and RMS \
     wrench error / |w_d| after that window";

impl RunSummary {
    /// The Table 1-like text: CF, PCs, dim(W), dim(T), planned vs achieved, time in CF, RMS
    /// wrench error in W (all and settled).
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{:<4} {:>5} {:>5} {:>8} {:>7} {:>9} {:>9} {:>9} {:>9} {:>8} {:>7} {:>7}  PCs (planned) -> achieved",
            "CF",
            "dimW",
            "dimT",
            "time[s]",
            "match%",
            "rmsF[N]",
            "rmsT[Nm]",
            "rmsF_s",
            "rmsT_s",
            "pen[mm]",
            "match_s",
            "errW_s"
        );
        let _ = writeln!(s, "{TABLE_LEGEND}");
        for c in &self.cfs {
            let achieved: Vec<String> = c
                .achieved
                .iter()
                .filter(|(_, f)| *f >= 0.05)
                .map(|(l, f)| format!("{l} {:.0}%", f * 100.0))
                .collect();
            let guard = match (c.guard_hold, c.guard_timed_out) {
                (Some(h), true) => format!(" [guard timed out after {h:.2} s]"),
                (Some(h), false) => format!(" [guard held {h:.2} s]"),
                _ => String::new(),
            };
            let settle = match (c.settle_hold, c.settle_timed_out) {
                (Some(h), true) => format!(" [settle timed out after {h:.2} s]"),
                (Some(h), false) => format!(" [settle held {h:.2} s]"),
                _ => String::new(),
            };
            let _ = writeln!(
                s,
                "{:<4} {:>5} {:>5} {:>8.2} {:>7.0} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>8.3} {:>6.1}% {:>6.1}%  {} -> {}{}{}{}",
                format!("CF{}", c.cf_index + 1),
                c.dim_wrench,
                c.dim_twist,
                c.time_in_cf,
                c.match_fraction * 100.0,
                c.rms_force_error_w,
                c.rms_torque_error_w,
                c.rms_force_error_w_settled,
                c.rms_torque_error_w_settled,
                c.max_penetration * 1e3,
                c.match_after_settle * 100.0,
                c.rms_wrench_error_rel * 100.0,
                c.label,
                achieved.join(", "),
                if c.reached { "" } else { "  ** NOT REACHED **" },
                guard,
                settle,
            );
        }
        let _ = writeln!(
            s,
            "{} ticks, {:.2} s simulated in {:.2} s; max penetration {:.3} mm, max force {:.1} N; stopped ticks {}, guarded ticks {}; every planned CF reached: {}",
            self.ticks,
            self.sim_time,
            self.wall_time,
            self.max_penetration * 1e3,
            self.max_force,
            self.stopped_ticks,
            self.guarded_ticks,
            self.all_reached
        );
        let _ = writeln!(
            s,
            "achieved CF sequence = planned: {}{}",
            self.sequence_as_planned,
            if self.transients.is_empty() {
                String::new()
            } else {
                let t: Vec<String> = self
                    .transients
                    .iter()
                    .map(|(l, t)| format!("{l} at {t:.2} s"))
                    .collect();
                format!(" (transients, seen < {MIN_CF_DWELL} s: {})", t.join("; "))
            }
        );
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table's second line is the legend, and it names every column of the header.
    #[test]
    fn the_table_has_a_legend_naming_every_column() {
        let summary: RunSummary = serde_json::from_value(serde_json::json!({
            "cfs": [], "ticks": 0, "sim_time": 0.0, "wall_time": 0.0, "stopped_ticks": 0,
            "guarded_ticks": 0, "achieved_sequence": [], "max_penetration": 0.0,
            "max_force": 0.0, "all_reached": false
        }))
        .unwrap();
        let table = summary.table();
        let mut lines = table.lines();
        let header = lines.next().unwrap();
        let legend = lines.next().unwrap();
        assert_eq!(legend, TABLE_LEGEND);
        let columns: Vec<&str> = header
            .split_whitespace()
            .take_while(|c| *c != "PCs")
            .skip(1) // CF
            .collect();
        assert_eq!(columns.len(), 11, "{header}");
        for c in columns {
            assert!(legend.contains(c), "the legend lacks {c}: {legend}");
        }
    }
}
