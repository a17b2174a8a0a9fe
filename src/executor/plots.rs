//! SVG plots like the paper's Figs 10–12: the measured wrench projected in `W`, the desired
//! wrench and the desired twist over time, with dotted vertical lines where the planned CF
//! changes.
//!
//! Each figure has a title and two stacked panels, as in the paper: force and torque (Figs 10
//! and 11), or linear and angular velocity (Fig. 12), since their units and scales differ. Each
//! panel has a time axis `t [s]` with ticks, a y axis with its unit, a legend, and the planned
//! CFs named `CF1`, `CF2`, … (the planned CF index + 1) at the start of each stretch. The x, y
//! and z components are red, green and blue in both panels.
//!
//! Text is written as SVG `<text>` elements in the `sans-serif` family and rendered by the SVG
//! viewer with its own font, so no font file is read or embedded: plotters without its `ttf`
//! or `ab_glyph` feature estimates text extents (for the label areas) from the font size.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::telemetry::TelemetryRecord;

const COLOURS: [RGBColor; 3] = [
    RGBColor(200, 0, 0),
    RGBColor(0, 150, 0),
    RGBColor(0, 0, 200),
];

/// Font family of all text; the SVG viewer picks the actual font.
const FONT: &str = "sans-serif";

/// Six plotted components of one telemetry record.
type Series<'a> = &'a dyn Fn(&TelemetryRecord) -> [f64; 6];

/// The six coordinates of a twist or wrench, as plotted.
fn six(v: crate::se3::Vector6) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}

/// What one figure shows: title, the caption line naming the frame and the reference point
/// (as the paper's captions do), per-panel y-axis labels and legend names (first panel:
/// components 0–2, second panel: components 3–5).
struct Figure<'a> {
    title: &'a str,
    caption: &'a str,
    y_desc: [&'a str; 2],
    names: [&'a str; 6],
    /// Legend entry of the overlay (wide pale lines), if any.
    overlay_name: Option<&'a str>,
}

const WRENCH_NAMES: [&str; 6] = ["fx", "fy", "fz", "τx", "τy", "τz"];
const WRENCH_DESC: [&str; 2] = ["force [N]", "torque [N·m]"];

/// Planned CF changes: `(t, planned CF index)` at the first record and at every record whose
/// planned CF differs from the previous one.
fn cf_stretches(records: &[TelemetryRecord]) -> Vec<(f64, usize)> {
    let mut out: Vec<(f64, usize)> = Vec::new();
    for r in records {
        if out.last().is_none_or(|&(_, cf)| cf != r.planned_index()) {
            out.push((r.t, r.planned_index()));
        }
    }
    out
}

/// What both panels of a figure plot: the records, the series and its overlay, the time range
/// and the planned CF stretches.
#[derive(Clone, Copy)]
struct PanelData<'a> {
    records: &'a [TelemetryRecord],
    series: Series<'a>,
    overlay: Option<Series<'a>>,
    span: (f64, f64),
    stretches: &'a [(f64, usize)],
}

/// Draws panel `half` (0: components 0–2, 1: components 3–5) of `fig` into `area`.
fn panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    data: PanelData<'_>,
    fig: &Figure<'_>,
    half: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    let PanelData {
        records,
        series,
        overlay,
        span: (t0, t1),
        stretches,
    } = data;
    let comps = 3 * half..3 * half + 3;
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for r in records {
        let s = series(r);
        let o = overlay.map(|o| o(r));
        for i in comps.clone() {
            for v in std::iter::once(s[i]).chain(o.map(|o| o[i])) {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if !lo.is_finite() || !hi.is_finite() || hi - lo < 1e-9 {
        let mid = if lo.is_finite() { 0.5 * (lo + hi) } else { 0.0 };
        lo = mid - 1.0;
        hi = mid + 1.0;
    }
    // Room above the data for the CF names.
    let (y0, y1) = (lo - 0.05 * (hi - lo), hi + 0.15 * (hi - lo));

    // The legend goes right of the plot, where it cannot hide data or CF names.
    let (plot_area, legend_area) = area.split_horizontally(area.dim_in_pixel().0 as i32 - 190);
    let mut chart = ChartBuilder::on(&plot_area)
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(t0..t1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(fig.y_desc[half])
        .x_labels(12)
        .y_labels(9)
        .light_line_style(BLACK.mix(0.04))
        .bold_line_style(BLACK.mix(0.12))
        .label_style((FONT, 17))
        .axis_desc_style((FONT, 19))
        .draw()?;
    // Zero line.
    chart.draw_series(LineSeries::new([(t0, 0.0), (t1, 0.0)], BLACK.mix(0.4)))?;
    // Dotted lines at planned CF changes, and the CF names.
    for (k, &(t, cf)) in stretches.iter().enumerate() {
        if k > 0 {
            let n = 60;
            let h = (y1 - y0) / n as f64;
            chart.draw_series((0..n).step_by(2).map(|j| {
                let y = y0 + j as f64 * h;
                PathElement::new(vec![(t, y), (t, y + h)], BLACK.mix(0.6))
            }))?;
        }
        // Alternate rows so that the names of short stretches do not overlap.
        let row = 4 + 18 * (k as i32 % 2);
        chart.draw_series(std::iter::once(
            EmptyElement::at((t, y1))
                + Text::new(format!("CF{}", cf + 1), (4, row), (FONT, 16).into_font()),
        ))?;
    }
    if let Some(o) = overlay {
        for (i, colour) in comps.clone().zip(COLOURS) {
            chart.draw_series(LineSeries::new(
                records.iter().map(|r| (r.t, o(r)[i])),
                colour.mix(0.35).stroke_width(3),
            ))?;
        }
    }
    let mut legend: Vec<(&str, ShapeStyle)> = Vec::new();
    for (i, colour) in comps.zip(COLOURS) {
        chart.draw_series(LineSeries::new(
            records.iter().map(|r| (r.t, series(r)[i])),
            colour,
        ))?;
        legend.push((fig.names[i], colour.stroke_width(2)));
    }
    if let Some(name) = fig.overlay_name {
        legend.push((name, BLACK.mix(0.3).stroke_width(4)));
    }
    for (k, (name, style)) in legend.into_iter().enumerate() {
        let y = 30 + 24 * k as i32;
        legend_area.draw(&PathElement::new(vec![(8, y), (36, y)], style))?;
        legend_area.draw(&Text::new(
            name,
            (44, y),
            TextStyle::from((FONT, 17).into_font()).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    Ok(())
}

fn plot(
    path: &Path,
    records: &[TelemetryRecord],
    series: Series<'_>,
    overlay: Option<Series<'_>>,
    fig: &Figure<'_>,
) -> Result<(), Box<dyn std::error::Error>> {
    let t0 = records.first().map_or(0.0, |r| r.t);
    let t1 = records.last().map_or(1.0, |r| r.t).max(t0 + 1e-6);
    let stretches = cf_stretches(records);
    let data = PanelData {
        records,
        series,
        overlay,
        span: (t0, t1),
        stretches: &stretches,
    };
    let root = SVGBackend::new(path, (1000, 800)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(fig.title, (FONT, 27))?;
    let (caption, root) = root.split_vertically(28);
    let (w, _) = caption.dim_in_pixel();
    caption.draw_text(
        fig.caption,
        &TextStyle::from((FONT, 17).into_font()).pos(Pos::new(HPos::Center, VPos::Top)),
        (w as i32 / 2, 2),
    )?;
    let panels = root.split_evenly((2, 1));
    for (half, area) in panels.iter().enumerate() {
        panel(area, data, fig, half)?;
    }
    root.present()?;
    Ok(())
}

/// Writes `fig10_wrench_in_w.svg` (measured wrench projected in W, with the desired wrench as
/// wide pale lines), `fig11_desired_wrench.svg` and `fig12_desired_twist.svg` into `dir`;
/// returns their paths. Each has a title, force/torque (or linear/angular velocity) panels with
/// labelled axes and legends, and the planned CFs marked `CF1`, `CF2`, ….
pub fn write_plots(
    dir: &Path,
    records: &[TelemetryRecord],
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    std::fs::create_dir_all(dir)?;
    // The frame the records are expressed in (the task frame); every plotted screw is reduced
    // to the setpoint's working point, the object's reference point (`subspaces.ref_point`).
    let frame = records
        .first()
        .map_or(crate::se3::Frame::Environment, |r| r.header.frame_id);
    let caption = |what: &str| {
        format!(
            "{what} expressed in the {} frame, reference point: the object reference point",
            frame_name(frame)
        )
    };
    let (wrench_caption, twist_caption) = (caption("Wrenches"), caption("Twists"));
    let a = dir.join("fig10_wrench_in_w.svg");
    let fig = Figure {
        title: "Fig. 10 — measured wrench projected in W",
        caption: &wrench_caption,
        y_desc: WRENCH_DESC,
        names: WRENCH_NAMES,
        overlay_name: Some("desired (wide, pale)"),
    };
    plot(
        &a,
        records,
        &|r| six(r.wrench_in_w.to_vector()),
        Some(&|r| six(r.desired_wrench.to_vector())),
        &fig,
    )?;
    let b = dir.join("fig11_desired_wrench.svg");
    let fig = Figure {
        title: "Fig. 11 — desired wrench",
        caption: &wrench_caption,
        y_desc: WRENCH_DESC,
        names: WRENCH_NAMES,
        overlay_name: None,
    };
    plot(
        &b,
        records,
        &|r| six(r.desired_wrench.to_vector()),
        None,
        &fig,
    )?;
    let c = dir.join("fig12_desired_twist.svg");
    let fig = Figure {
        title: "Fig. 12 — desired twist",
        caption: &twist_caption,
        y_desc: ["linear velocity [m/s]", "angular velocity [rad/s]"],
        names: ["vx", "vy", "vz", "ωx", "ωy", "ωz"],
        overlay_name: None,
    };
    plot(
        &c,
        records,
        &|r| six(r.desired_twist.to_vector()),
        None,
        &fig,
    )?;
    Ok(vec![a, b, c])
}

/// The frame's name in a caption.
fn frame_name(frame: crate::se3::Frame) -> &'static str {
    use crate::se3::Frame;
    match frame {
        Frame::Environment => "environment (task)",
        Frame::Object => "object",
        Frame::RobotBase => "robot base",
        Frame::Flange => "flange",
        Frame::Sensor => "sensor",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::Pose;

    fn record(tick: u64, cf: usize) -> TelemetryRecord {
        use crate::se3::{Frame, Twist, Vector6, Wrench};
        let t = tick as f64 * 0.01;
        let at = nalgebra::Point3::new(0.1, 0.2, 0.3);
        let w = Vector6::new(t, -t, 2.0 * t, 0.1 * t, -0.1 * t, 0.05);
        let wrench = |v: Vector6| Wrench::from_vector(&v, Frame::Environment, at);
        let mut r = crate::executor::telemetry::test_record(tick);
        r.planned_cf.cf_index = Some(cf);
        r.pose = Pose::identity();
        r.wrench = wrench(w);
        r.desired_wrench = wrench(w.add_scalar(0.5));
        r.wrench_in_w = wrench(w);
        r.desired_twist = Twist::from_vector(
            &Vector6::new(0.01, 0.0, -0.01, 0.0, 0.02, 0.0),
            Frame::Environment,
            at,
        );
        r
    }

    #[test]
    fn plots_have_titles_axes_legends_and_cf_labels() {
        let records: Vec<_> = (0..300).map(|k| record(k, (k / 100) as usize)).collect();
        let dir = std::env::temp_dir().join(format!("cfplan-plots-test-{}", std::process::id()));
        let paths = write_plots(&dir, &records).unwrap();
        assert_eq!(paths.len(), 3);
        let svgs: Vec<String> = paths
            .iter()
            .map(|p| std::fs::read_to_string(p).unwrap())
            .collect();
        // The contents of the SVG's `<text>` elements.
        let texts = |svg: &str| -> Vec<String> {
            svg.split("<text")
                .skip(1)
                .filter_map(|e| {
                    let body = e.split_once("</text>")?.0;
                    Some(body.split_once('>')?.1.to_string())
                })
                .collect()
        };
        let has_text = |svg: &str, s: &str| texts(svg).iter().any(|t| t.contains(s));
        let titles = [
            "Fig. 10 — measured wrench projected in W",
            "Fig. 11 — desired wrench",
            "Fig. 12 — desired twist",
        ];
        for (k, (svg, title)) in svgs.iter().zip(titles).enumerate() {
            assert!(has_text(svg, title), "{title}");
            // The caption names the frame and the reference point, as the paper's do.
            let what = if k < 2 { "Wrenches" } else { "Twists" };
            assert!(
                has_text(
                    svg,
                    &format!(
                        "{what} expressed in the environment (task) frame, reference point: \
                         the object reference point"
                    )
                ),
                "{title}: {:?}",
                texts(svg)
            );
            assert!(has_text(svg, "t [s]"));
            for cf in ["CF1", "CF2", "CF3"] {
                assert!(has_text(svg, cf), "{title}: {cf}");
            }
            assert!(!has_text(svg, "CF4"));
            // Tick labels on the time axis.
            let ticks = texts(svg)
                .iter()
                .filter(|t| t.trim().parse::<f64>().is_ok())
                .count();
            assert!(ticks >= 10, "{title}: {ticks} tick labels");
        }
        for svg in &svgs[..2] {
            for s in [
                "force [N]",
                "torque [N·m]",
                "fx",
                "fy",
                "fz",
                "τx",
                "τy",
                "τz",
            ] {
                assert!(has_text(svg, s), "{s}");
            }
        }
        assert!(has_text(&svgs[0], "desired (wide, pale)"));
        for s in [
            "linear velocity [m/s]",
            "angular velocity [rad/s]",
            "vx",
            "vy",
            "vz",
            "ωx",
            "ωy",
            "ωz",
        ] {
            assert!(has_text(&svgs[2], s), "{s}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
