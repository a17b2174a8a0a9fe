//! The Table 1-like summary printed by `plan` and `demo`.

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use cfplan::task_generator::CompliantTask;

/// The summary table: one row per contact formation of the path, in path order, with its
/// planned time, the rest it includes, the expected settle time and the guard's limits;
/// `labels` are indexed by CF index.
pub fn table_with_labels(labels: &[String], ctg: &CompliantTask) -> String {
    let mut s = String::new();
    let n = ctg.norms();
    let _ = writeln!(
        s,
        "{:<4} {:<66} {:>6} {:>6} {:>9} {:>9} {:>8} {:>9} {:>9} {:>10}",
        "CF",
        "principal contacts",
        "dim W",
        "dim T",
        "segments",
        "time (s)",
        "rest (s)",
        "settle(s)",
        "guard (s)",
        "approach"
    );
    for span in ctg.cf_spans() {
        let settle = span
            .settle
            .map_or_else(|| "-".to_owned(), |x| format!("{:.2}", x.expected_s));
        let (guard, approach) = span.guard.map_or_else(
            || ("-".to_owned(), "-".to_owned()),
            |g| {
                (
                    format!("≤{:.2}", g.max_wait_s),
                    format!("{:.1}mm/s", g.approach_speed * 1e3),
                )
            },
        );
        let _ = writeln!(
            s,
            "{:<4} {:<66} {:>6} {:>6} {:>9} {:>9.2} {:>8.2} {:>9} {:>9} {:>10}",
            format!("CF{}", span.cf_index + 1),
            labels
                .get(span.cf_index)
                .cloned()
                .unwrap_or_else(|| format!("CF{}", span.cf_index + 1)),
            span.dim_wrench,
            6 - span.dim_wrench,
            span.segment_count,
            span.duration,
            span.rest_s,
            settle,
            guard,
            approach
        );
    }
    let _ = writeln!(
        s,
        "\nnorms: l_t = {:.3} m, l_w = {:.3} m, E_kin = {:.4e} J, E_pot = {:.4} J per wrench DOF",
        n.twist_length, n.wrench_length, n.kinetic_energy, n.potential_energy
    );
    let _ = writeln!(
        s,
        "resulting speeds (eq 4 with eq 8): pure translation {:.4} m/s, pure rotation {:.4} rad/s",
        n.pure_translation_speed(),
        n.pure_rotation_speed()
    );
    let _ = writeln!(
        s,
        "{} setpoints at {} Hz over {:.2} s",
        ctg.setpoint_count(),
        ctg.config().rate_hz,
        ctg.duration()
    );
    s
}

/// Writes every setpoint of `ctg` as one JSON line to `path`, streaming.
pub fn write_ndjson(ctg: &CompliantTask, path: &Path) -> std::io::Result<u64> {
    let file = std::fs::File::create(path)?;
    let mut w = std::io::BufWriter::new(file);
    let mut count = 0;
    for sp in ctg.setpoints() {
        serde_json::to_writer(&mut w, &sp)?;
        w.write_all(b"\n")?;
        count += 1;
    }
    w.flush()?;
    Ok(count)
}
