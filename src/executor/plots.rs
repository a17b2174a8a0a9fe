//! SVG plots like the paper's Figs 10–12: the measured wrench projected in `W`, the desired
//! wrench and the desired twist over time, with dotted vertical lines where the planned CF
//! changes. No text is drawn (plotters' text needs font files); the series order and colours
//! are fixed: x, y, z force (or linear) components red, green, blue; torque (angular)
//! components dashed-looking lighter tones of the same.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::telemetry::TelemetryRecord;

const COLOURS: [RGBColor; 6] = [
    RGBColor(200, 0, 0),
    RGBColor(0, 150, 0),
    RGBColor(0, 0, 200),
    RGBColor(255, 140, 140),
    RGBColor(120, 220, 120),
    RGBColor(130, 130, 255),
];

/// Six plotted components of one telemetry record.
type Series<'a> = &'a dyn Fn(&TelemetryRecord) -> [f64; 6];

fn plot(
    path: &Path,
    records: &[TelemetryRecord],
    series: Series<'_>,
    overlay: Option<Series<'_>>,
) -> Result<(), Box<dyn std::error::Error>> {
    let t0 = records.first().map_or(0.0, |r| r.t);
    let t1 = records.last().map_or(1.0, |r| r.t).max(t0 + 1e-6);
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for r in records {
        for v in series(r)
            .into_iter()
            .chain(overlay.map(|o| o(r)).into_iter().flatten())
        {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() || hi - lo < 1e-9 {
        lo = -1.0;
        hi = 1.0;
    }
    let pad = 0.05 * (hi - lo);
    let root = SVGBackend::new(path, (1000, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .margin(20)
        .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))?;
    // Axes: zero line and frame.
    chart.draw_series(LineSeries::new([(t0, 0.0), (t1, 0.0)], BLACK.mix(0.4)))?;
    chart.draw_series(LineSeries::new(
        [
            (t0, lo - pad),
            (t1, lo - pad),
            (t1, hi + pad),
            (t0, hi + pad),
            (t0, lo - pad),
        ],
        BLACK,
    ))?;
    // Dotted lines at planned CF changes.
    for w in records.windows(2) {
        if w[0].planned_cf != w[1].planned_cf {
            let t = w[1].t;
            let n = 40;
            let h = (hi - lo + 2.0 * pad) / n as f64;
            for k in (0..n).step_by(2) {
                let y = lo - pad + k as f64 * h;
                chart.draw_series(LineSeries::new([(t, y), (t, y + h)], BLACK.mix(0.6)))?;
            }
        }
    }
    for (i, colour) in COLOURS.iter().enumerate() {
        if let Some(o) = overlay {
            chart.draw_series(LineSeries::new(
                records.iter().map(|r| (r.t, o(r)[i])),
                colour.mix(0.35).stroke_width(3),
            ))?;
        }
        chart.draw_series(LineSeries::new(
            records.iter().map(|r| (r.t, series(r)[i])),
            colour,
        ))?;
    }
    root.present()?;
    Ok(())
}

/// Writes `fig10_wrench_in_w.svg` (measured wrench projected in W, with the desired wrench as
/// wide pale lines), `fig11_desired_wrench.svg` and `fig12_desired_twist.svg` into `dir`;
/// returns their paths.
pub fn write_plots(
    dir: &Path,
    records: &[TelemetryRecord],
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    std::fs::create_dir_all(dir)?;
    let a = dir.join("fig10_wrench_in_w.svg");
    plot(&a, records, &|r| r.wrench_in_w, Some(&|r| r.desired_wrench))?;
    let b = dir.join("fig11_desired_wrench.svg");
    plot(&b, records, &|r| r.desired_wrench, None)?;
    let c = dir.join("fig12_desired_twist.svg");
    plot(&c, records, &|r| r.desired_twist, None)?;
    Ok(vec![a, b, c])
}
