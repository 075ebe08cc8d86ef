//! Progress bars for long work: drawn on standard error when it is a terminal, silent when piped.
//! A bar is also the library's [`jaggies::progress::Progress`], so the library reports to it
//! directly.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::IsTerminal;

/// A bar counting `total` steps; hidden unless standard error is a terminal.
pub fn bar(total: u64, what: &str) -> Bar {
    styled(total, what, "{msg} [{bar:40}] {pos}/{len} ({rate}, {eta} left)")
}

/// A bar over `total` units of work that are not worth counting aloud (the scaling study's units
/// are `n` per centre swept, billions of them): a percentage and the time left.
pub fn work_bar(total: u64, what: &str) -> Bar {
    styled(total, what, "{msg} [{bar:40}] {percent}% ({eta} left)")
}

fn styled(total: u64, what: &str, template: &str) -> Bar {
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(template)
            .expect("a valid template")
            .with_key("rate", |state: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{}/s", rate(state.per_sec()));
            })
            .progress_chars("=> "),
    );
    bar.set_message(what.to_string());
    Bar(bar)
}

/// A spinner for work of unknown length, ticking on its own; hidden unless standard error is a
/// terminal.
pub fn spinner(what: &str) -> Bar {
    let bar = if std::io::stderr().is_terminal() { ProgressBar::new_spinner() } else { ProgressBar::hidden() };
    bar.set_message(what.to_string());
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    Bar(bar)
}

/// A rate for people: `1,963`, `42.5`, `0.75` (the bar's own format showed `1,962.7195`).
pub fn rate(per_second: f64) -> String {
    if !per_second.is_finite() {
        return "-".into();
    }
    if per_second >= 100.0 {
        let whole = per_second.round() as u64;
        let digits = whole.to_string();
        let mut out = String::new();
        for (k, c) in digits.chars().enumerate() {
            if k > 0 && (digits.len() - k) % 3 == 0 {
                out.push(',');
            }
            out.push(c);
        }
        out
    } else if per_second >= 10.0 {
        format!("{per_second:.1}")
    } else {
        format!("{per_second:.2}")
    }
}

/// A progress bar (see [`bar`]).
pub struct Bar(ProgressBar);

impl Bar {
    pub fn finish_and_clear(&self) {
        self.0.finish_and_clear();
    }

    /// Says what is being done now.
    pub fn set_message(&self, what: String) {
        self.0.set_message(what);
    }

    /// Runs `f` (which prints) with the bar cleared, then draws the bar again below its output.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        self.0.suspend(f)
    }
}

impl jaggies::progress::Progress for Bar {
    fn advance(&self, units: u64) -> bool {
        self.0.inc(units);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::rate;

    #[test]
    fn rates_read_as_people_write_them() {
        assert_eq!(rate(1962.7195), "1,963");
        assert_eq!(rate(1_234_567.0), "1,234,567");
        assert_eq!(rate(42.46), "42.5");
        assert_eq!(rate(0.75), "0.75");
        assert_eq!(rate(f64::INFINITY), "-");
    }
}
