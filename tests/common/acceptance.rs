//! The acceptance figures of issue 14 item 5 for one executed stream, shared by the cube-corner
//! tests (`tests/executor.rs`) and the assembly tasks (`tests/assembly.rs`): for every planned
//! CF, the simulator's ground-truth CF (the classification of the simulated object pose, not
//! the executor's recogniser) is the planned one on at least 98 % of its ticks after the 0.3 s
//! settling window, the RMS wrench error in W after it is at most 5 % of |w_d|, the
//! penetration at most 0.5 mm, no guard or settle timed out; the achieved CF sequence is the
//! planned one.

use cfplan::executor::RunSummary;

/// The smallest share of a CF's settled ticks whose true CF is the planned one.
pub const MIN_MATCH_AFTER_SETTLE: f64 = 0.98;
/// The largest RMS wrench error in W after settling, relative to |w_d|.
pub const MAX_RMS_WRENCH_ERROR_REL: f64 = 0.05;
/// The deepest penetration (m).
pub const MAX_PENETRATION: f64 = 0.5e-3;

/// Every acceptance figure of `s` that fails, one line each naming the CF and the figure
/// (empty: accepted). `run` names the run in the lines.
pub fn acceptance_failures(s: &RunSummary, run: &str) -> Vec<String> {
    let mut failures = Vec::new();
    if !s.sequence_as_planned {
        failures.push(format!(
            "{run}: achieved CF sequence {:?} is not the planned one",
            s.achieved_sequence
        ));
    }
    for c in &s.cfs {
        let cf = format!("{run} CF{} ({})", c.cf_index + 1, c.label);
        if c.ticks_after_settle == 0 {
            failures.push(format!("{cf}: no tick after the settling window"));
            continue;
        }
        if c.match_after_settle < MIN_MATCH_AFTER_SETTLE {
            failures.push(format!(
                "{cf}: true CF = planned on {:.1} % of the settled ticks (≥ 98 % required)",
                c.match_after_settle * 100.0
            ));
        }
        if c.rms_wrench_error_rel.is_nan() || c.rms_wrench_error_rel > MAX_RMS_WRENCH_ERROR_REL {
            failures.push(format!(
                "{cf}: RMS wrench error in W {:.1} % of |w_d| (≤ 5 % required)",
                c.rms_wrench_error_rel * 100.0
            ));
        }
        if c.max_penetration.is_nan() || c.max_penetration > MAX_PENETRATION {
            failures.push(format!(
                "{cf}: penetration {:.3} mm (≤ 0.5 mm required)",
                c.max_penetration * 1e3
            ));
        }
        if c.guard_timed_out || c.settle_timed_out {
            failures.push(format!(
                "{cf}: guard timed out {}, settle timed out {}",
                c.guard_timed_out, c.settle_timed_out
            ));
        }
    }
    failures
}

/// Panics with every failing acceptance figure of `s` (and its table) unless all hold.
pub fn assert_accepted(s: &RunSummary, run: &str) {
    let failures = acceptance_failures(s, run);
    assert!(
        failures.is_empty(),
        "{}\n{}",
        failures.join("\n"),
        s.table()
    );
}
