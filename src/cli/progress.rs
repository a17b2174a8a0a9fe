//! Progress of the pipeline (models, graph generation, planning, task generator) on standard
//! error: one bar (indicatif) over the whole pipeline, labelled with the current stage, when
//! stderr is a terminal; otherwise one line per stage with its elapsed time, so logs and pipes
//! stay readable.

use std::io::IsTerminal;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

/// Resolution of the bar: the pipeline's fraction in [0, 1] becomes a position in `0..=STEPS`.
const STEPS: u64 = 1000;

/// Reports the stages of a pipeline; feed it `(stage, fraction)` pairs through
/// [`StageProgress::callback`].
pub struct StageProgress {
    started: Instant,
    stage: String,
    bar: Option<ProgressBar>,
    terminal: bool,
}

impl StageProgress {
    /// A reporter that draws bars when stderr is a terminal.
    pub fn new() -> Self {
        Self {
            started: Instant::now(),
            stage: String::new(),
            bar: None,
            terminal: std::io::stderr().is_terminal(),
        }
    }

    /// Records that the pipeline is in `stage`, `fraction` of the way through (0 to 1; NaN
    /// or out-of-range values are clamped).
    pub fn update(&mut self, stage: &str, fraction: f64) {
        let f = if fraction.is_nan() {
            0.0
        } else {
            fraction.clamp(0.0, 1.0)
        };
        let position = (f * STEPS as f64).round() as u64;
        if stage != self.stage {
            self.stage = stage.to_owned();
            if self.terminal {
                let bar = self.bar.get_or_insert_with(|| {
                    ProgressBar::new(STEPS).with_style(
                        ProgressStyle::with_template(
                            "  {elapsed:>4} {wide_bar} {percent:>3}% {msg}",
                        )
                        .unwrap_or_else(|_| ProgressStyle::default_bar()),
                    )
                });
                bar.set_message(stage.to_owned());
                bar.set_position(position);
                // Past the draw rate limit too: a stage shorter than a frame (planning the
                // cube corner takes well under 50 ms) is still shown.
                bar.force_draw();
            } else {
                eprintln!(
                    "  [{:>6.2} s] {stage}",
                    self.started.elapsed().as_secs_f64()
                );
            }
        }
        if let Some(bar) = &self.bar {
            bar.set_position(position);
        }
    }

    /// The `FnMut(&str, f64)` the library's pipeline takes.
    pub fn callback(&mut self) -> impl FnMut(&str, f64) + '_ {
        move |stage, fraction| self.update(stage, fraction)
    }

    fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish();
        }
    }
}

impl Drop for StageProgress {
    fn drop(&mut self) {
        self.finish();
    }
}
