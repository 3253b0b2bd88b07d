//! A progress bar on stderr that appears only when work takes more than a moment, and shows
//! an estimate of the time left only once there is a rate to base it on.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Work shorter than this shows no bar.
const SHOW_AFTER: Duration = Duration::from_millis(400);

/// The estimate of the time left appears once this fraction (in thousandths) of the work
/// is done: before, the rate is a guess (a first tile that takes long, a mesh still being
/// set up) and indicatif's estimate says things like "2w".
const ETA_AFTER_PER_MILLE: u64 = 20;

/// The bar's layout without and with the estimate of the time left.
fn style(eta: bool) -> ProgressStyle {
    let template = if eta {
        "{msg:>9} [{bar:40}] {percent:>3}% {elapsed_precise} (eta {eta})"
    } else {
        "{msg:>9} [{bar:40}] {percent:>3}% {elapsed_precise}"
    };
    ProgressStyle::with_template(template).expect("valid template").progress_chars("=> ")
}

/// Whether `done` of `total` is enough progress for a rate.
fn measurable(done: u64, total: u64) -> bool {
    done > 0 && done.saturating_mul(1000) >= total.saturating_mul(ETA_AFTER_PER_MILLE)
}

/// A bar that stays hidden until [`SHOW_AFTER`] has passed.
pub struct Bar {
    bar: ProgressBar,
    start: Instant,
    shown: AtomicBool,
    eta: AtomicBool,
    quiet: bool,
}

impl Bar {
    /// A hidden bar labelled `what`; `quiet` keeps it hidden.
    pub fn new(what: &str, quiet: bool) -> Bar {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        bar.set_style(style(false));
        bar.set_message(what.to_string());
        Bar { bar, start: Instant::now(), shown: AtomicBool::new(false), eta: AtomicBool::new(false), quiet }
    }

    /// Reports `done` of `total` units.
    pub fn update(&self, done: u64, total: u64) {
        if self.quiet {
            return;
        }
        if !self.shown.load(Ordering::Relaxed)
            && self.start.elapsed() >= SHOW_AFTER
            && !self.shown.swap(true, Ordering::AcqRel)
        {
            self.bar.set_length(total);
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        if !self.eta.load(Ordering::Relaxed)
            && measurable(done, total)
            && !self.eta.swap(true, Ordering::AcqRel)
        {
            // The rate from here on, not from the start (which may include set-up).
            self.bar.reset_eta();
            self.bar.set_style(style(true));
        }
        self.bar.set_length(total);
        self.bar.set_position(done);
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_waits_for_measurable_progress() {
        assert!(!measurable(0, 1000));
        assert!(!measurable(19, 1000));
        assert!(measurable(20, 1000));
        assert!(measurable(1, 1), "one unit of one is all of it");
        assert!(!measurable(0, 0));
        assert!(!measurable(1, u64::MAX));
    }
}
