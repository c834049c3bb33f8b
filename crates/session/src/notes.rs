//! What the page says in words: the warnings of a link, bounded, and the gait metrics as text,
//! "standing" when nothing steps.

use carausius_sim::GaitMetrics;

/// `s` with its first letter a capital (the page's texts begin in ASCII; the Unicode case
/// tables would cost the page's bundle kilobytes).
pub fn capitalised(s: &str) -> String {
    let mut s = s.to_string();
    if let Some(first) = s.get_mut(..1) {
        first.make_ascii_uppercase();
    }
    s
}

/// Most warnings shown at once.
pub const MAX_WARNINGS: usize = 4;
/// Longest warning shown, characters (a longer one is cut, with "…").
pub const MAX_WARNING_CHARS: usize = 160;

/// The warnings to show: each once, each at most [`MAX_WARNING_CHARS`] long, at most
/// [`MAX_WARNINGS`] of them and a count of the rest, so that a long bad link cannot fill the
/// page.
pub fn bounded_warnings(warnings: &[String]) -> Vec<String> {
    let mut seen: Vec<&str> = Vec::new();
    for w in warnings {
        if !seen.contains(&w.as_str()) {
            seen.push(w);
        }
    }
    let mut out: Vec<String> = seen
        .iter()
        .take(MAX_WARNINGS)
        .map(|w| {
            if w.chars().count() > MAX_WARNING_CHARS {
                let cut: String = w.chars().take(MAX_WARNING_CHARS - 1).collect();
                format!("{cut}…")
            } else {
                w.to_string()
            }
        })
        .collect();
    if seen.len() > MAX_WARNINGS {
        out.push(format!("and {} more", seen.len() - MAX_WARNINGS));
    }
    out
}

/// The metrics as the page shows them: gait, TCS, swing and stance durations. "standing"
/// and dashes when no leg stepped in the window.
pub struct MetricsText {
    pub gait: String,
    pub tcs: String,
    pub swing: String,
    pub stance: String,
}

impl MetricsText {
    pub fn of(m: &GaitMetrics) -> MetricsText {
        let stepping = m.swing_duration.is_finite() && m.swing_duration > 0.0;
        if !stepping {
            return MetricsText {
                gait: "standing".into(),
                tcs: "–".into(),
                swing: "–".into(),
                stance: "–".into(),
            };
        }
        let seconds = |v: f64| {
            if v.is_finite() {
                format!("{v:.3} s")
            } else {
                "–".into()
            }
        };
        MetricsText {
            gait: m.gait.clone(),
            tcs: if m.tcs.is_finite() {
                format!("{:.2}", m.tcs)
            } else {
                "–".into()
            },
            swing: seconds(m.swing_duration),
            stance: seconds(m.stance_duration),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Command, Session};

    #[test]
    fn warnings_are_few_short_and_each_once() {
        let long = "x".repeat(5000);
        let mut w = vec![
            long.clone(),
            long.clone(),
            "s=abc: not a number".to_string(),
        ];
        w.extend((0..50).map(|i| format!("key{i}: unknown")));
        let out = bounded_warnings(&w);
        assert_eq!(out.len(), MAX_WARNINGS + 1);
        assert!(out.iter().all(|w| w.chars().count() <= MAX_WARNING_CHARS));
        assert!(out[0].ends_with('…'));
        assert_eq!(out[1], "s=abc: not a number");
        assert_eq!(out[MAX_WARNINGS], "and 48 more");
        assert!(bounded_warnings(&[]).is_empty());
        // A long bad link opened in a session.
        let link = format!(
            "v1&{}",
            (0..400)
                .map(|i| format!("q{i}=zz"))
                .collect::<Vec<_>>()
                .join("&")
        );
        let s = Session::from_link(&link);
        let shown: usize = bounded_warnings(s.warnings()).iter().map(|w| w.len()).sum();
        assert!(
            shown <= (MAX_WARNINGS + 1) * MAX_WARNING_CHARS * 3,
            "{shown} bytes"
        );
    }

    #[test]
    fn metrics_say_standing_when_nothing_steps_and_the_gait_when_it_walks() {
        let mut s = Session::new();
        s.apply(Command::SetSpeed { speed: 0.0 });
        s.fast_forward(12.0);
        let t = MetricsText::of(s.metrics().unwrap());
        assert_eq!((t.gait.as_str(), t.swing.as_str()), ("standing", "–"));
        s.apply(Command::SetSpeed { speed: 60.0 });
        s.fast_forward(12.0);
        let t = MetricsText::of(s.metrics().unwrap());
        assert_ne!(t.gait, "standing");
        assert!(t.swing.ends_with(" s") && !t.swing.contains("NaN"));
    }
}
