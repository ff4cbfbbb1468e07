//! The progress bar of a long run: simulated time against end time, steps per second, frames.
//!
//! Drawn on stderr only when a person is watching: it hides itself when stderr is not a
//! terminal, when the `CI` environment variable is set, or with [`ProgressOptions::quiet`].
//! Apart from this bar the library prints nothing.

use std::ffi::OsStr;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

use acme_shape::Real;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::{FrameError, ProgressOptions};

/// The bar's length in ticks: simulated time is shown in steps of 1/10 000 of the end time.
const TICKS: u64 = 10_000;
/// Redraw the message at most this often (the update is then a clock read per step).
const REFRESH: Duration = Duration::from_millis(100);

/// A progress bar over simulated time.
///
/// Available with feature `progress`.
#[derive(Debug)]
pub struct Progress {
    bar: ProgressBar,
    end_time: Real,
    /// (step, wall clock) of the first update, for steps per second.
    first: Option<(u64, Instant)>,
    /// Simulated time at the first update, for the estimate of the time left.
    first_time: Real,
    last_refresh: Option<Instant>,
    frames: u64,
    step: u64,
    time: Real,
}

/// Whether a bar should draw: not quiet, `CI` not set (empty, `0` and `false` count as unset),
/// and stderr a terminal.
fn should_draw(quiet: bool, ci: Option<&OsStr>, stderr_is_terminal: bool) -> bool {
    let ci_set = ci.is_some_and(|v| {
        let v = v.to_string_lossy();
        let v = v.trim();
        !(v.is_empty() || v == "0" || v.eq_ignore_ascii_case("false"))
    });
    !quiet && !ci_set && stderr_is_terminal
}

impl Progress {
    /// A bar for a run that ends at simulated time `end_time` (seconds).
    ///
    /// # Errors
    /// [`FrameError::BadOption`] if `end_time` is not positive and finite.
    pub fn new(end_time: Real, options: ProgressOptions) -> Result<Self, FrameError> {
        let ci = std::env::var_os("CI");
        let draw = should_draw(
            options.quiet,
            ci.as_deref(),
            std::io::stderr().is_terminal(),
        );
        Self::with_target(
            end_time,
            if draw {
                ProgressDrawTarget::stderr()
            } else {
                ProgressDrawTarget::hidden()
            },
        )
    }

    /// A bar that never draws (for tests and library callers that report otherwise).
    ///
    /// # Errors
    /// As [`Progress::new`].
    pub fn hidden(end_time: Real) -> Result<Self, FrameError> {
        Self::with_target(end_time, ProgressDrawTarget::hidden())
    }

    fn with_target(end_time: Real, target: ProgressDrawTarget) -> Result<Self, FrameError> {
        if !(end_time.is_finite() && end_time > 0.0) {
            return Err(FrameError::BadOption {
                field: "Progress::end_time",
                reason: format!("must be positive and finite, got {end_time}"),
            });
        }
        let style = ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {percent:>3}% eta {eta} {msg}",
        )
        .map_err(|e| FrameError::ProgressTemplate(e.to_string()))?;
        let bar = ProgressBar::with_draw_target(Some(TICKS), target).with_style(style);
        Ok(Self {
            bar,
            end_time,
            first: None,
            first_time: 0.0,
            last_refresh: None,
            frames: 0,
            step: 0,
            time: 0.0,
        })
    }

    /// Reports the state at the end of a step. Cheap enough to call every step: the bar is
    /// redrawn at most ten times a second.
    pub fn update(&mut self, step: u64, time: Real) {
        self.step = step;
        self.time = time;
        let now = Instant::now();
        if self.first.is_none() {
            self.first = Some((step, now));
            self.first_time = time;
        }
        if self
            .last_refresh
            .is_some_and(|last| now.duration_since(last) < REFRESH)
        {
            return;
        }
        self.last_refresh = Some(now);
        self.redraw();
    }

    /// Moves the end the bar runs to (s): a run that learns it will stop sooner (the contact
    /// it waits for has ended) shows its real end and ETA from then on. A value that is not
    /// positive and finite is ignored.
    pub fn set_end_time(&mut self, end_time: Real) {
        if end_time.is_finite() && end_time > 0.0 {
            self.end_time = end_time;
        }
    }

    /// The end the bar runs to (s).
    #[must_use]
    pub fn end_time(&self) -> Real {
        self.end_time
    }

    /// Reports how many frames have been written so far.
    pub fn set_frames_written(&mut self, frames: u64) {
        self.frames = frames;
    }

    /// Steps per second of wall time since the first update (0 before two updates).
    #[must_use]
    pub fn steps_per_second(&self) -> Real {
        self.first.map_or(0.0, |(step0, t0)| {
            let secs = t0.elapsed().as_secs_f64();
            if secs > 0.0 {
                self.step.saturating_sub(step0) as Real / secs
            } else {
                0.0
            }
        })
    }

    /// Wall-clock seconds left at the simulated-time rate since the first update (`None`
    /// before the run has advanced): what the bar shows as the ETA.
    #[must_use]
    pub fn eta_seconds(&self) -> Option<Real> {
        let (_, t0) = self.first?;
        let wall = t0.elapsed().as_secs_f64();
        let done = self.time - self.first_time;
        (done > 0.0 && wall > 0.0).then(|| ((self.end_time - self.time) * wall / done).max(0.0))
    }

    /// True when the bar draws nothing (not a terminal, `CI`, or quiet).
    #[must_use]
    pub fn is_hidden(&self) -> bool {
        self.bar.is_hidden()
    }

    /// The text shown beside the bar.
    #[must_use]
    pub fn message(&self) -> String {
        let eta = self
            .eta_seconds()
            .map_or_else(|| "ETA -".to_string(), |s| format!("ETA {s:.0} s"));
        format!(
            "t {:.4e} / {:.4e} s · step {} · {:.0} steps/s · {eta} · {} frames",
            self.time,
            self.end_time,
            self.step,
            self.steps_per_second(),
            self.frames
        )
    }

    fn redraw(&self) {
        if self.bar.is_hidden() {
            return;
        }
        // Display only: a time past the end (the last step overshoots) shows as 100 %.
        let fraction = (self.time / self.end_time).clamp(0.0, 1.0);
        self.bar
            .set_position((fraction * TICKS as Real).round() as u64);
        self.bar.set_message(self.message());
    }

    /// Draws the final state and leaves the bar on screen.
    pub fn finish(self) {
        self.redraw();
        self.bar.finish();
    }
}

#[cfg(test)]
mod tests {
    use super::should_draw;
    use std::ffi::OsStr;

    #[test]
    fn draws_only_for_a_person_at_a_terminal() {
        assert!(should_draw(false, None, true));
        assert!(!should_draw(true, None, true), "quiet");
        assert!(!should_draw(false, None, false), "not a terminal");
        assert!(
            !should_draw(false, Some(OsStr::new("true")), true),
            "CI=true"
        );
        assert!(!should_draw(false, Some(OsStr::new("1")), true), "CI=1");
        assert!(should_draw(false, Some(OsStr::new("")), true), "CI empty");
        assert!(
            should_draw(false, Some(OsStr::new("false")), true),
            "CI=false"
        );
    }
}
