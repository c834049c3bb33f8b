//! Lessons: guided paths through the paper. A lesson is a sequence of steps; each step asks the
//! student a question, sets up an experiment (a preset or a link, and for a comparison a second
//! insect B), names the moment to watch and says what they should have seen.
//!
//! Lessons are data: one JSON file per lesson in the repository's `lessons/` folder, gathered
//! at build time (see `build.rs`), so a teacher writes a new one without Rust. The fields:
//!
//! ```json
//! { "id": "paper", "title": "…", "goal": "…", "minutes": 45, "steps": [
//!   { "title": "…", "question": "…",
//!     "preset": "fig3a",            (or "link": "v2&s=100", a link copied from the page)
//!     "b": "v2&off=1,1c",           (optional: compare with insect B of this link)
//!     "watch_at": 4.0, "watch": "…", "seen": "…" } ] }
//! ```
//!
//! A lesson and its step travel in the page's link as `?lesson=ID&step=N` (N from 1).

use serde::Deserialize;

use crate::{Command, Session};

include!(concat!(env!("OUT_DIR"), "/lessons.rs"));

/// A guided path: steps in order.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    /// The lesson's id in links.
    pub id: String,
    pub title: String,
    /// What the students learn, in a sentence (the teacher's guide says it).
    pub goal: String,
    /// How long the lesson takes a class, minutes.
    pub minutes: u32,
    pub steps: Vec<Step>,
}

/// One step of a lesson.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    pub title: String,
    /// The question put to the student.
    pub question: String,
    /// The experiment: a preset's id …
    #[serde(default)]
    pub preset: Option<String>,
    /// … or a link (a fragment `v2&…`, or a whole URL).
    #[serde(default)]
    pub link: Option<String>,
    /// Insect B's link, for a comparison.
    #[serde(default)]
    pub b: Option<String>,
    /// Simulated time from which the moment to watch is on screen, s.
    #[serde(default)]
    pub watch_at: f64,
    /// What to watch.
    pub watch: String,
    /// What the student should have seen.
    pub seen: String,
}

impl Lesson {
    /// Reads a lesson file, checking what the type cannot: at least one step, a known preset
    /// or a link for each, a watch time that is a time.
    pub fn parse(text: &str) -> Result<Lesson, String> {
        let lesson: Lesson = serde_json::from_str(text).map_err(|e| e.to_string())?;
        if lesson.steps.is_empty() {
            return Err(format!("lesson {}: no steps", lesson.id));
        }
        for (k, s) in lesson.steps.iter().enumerate() {
            let at = format!("lesson {} step {}", lesson.id, k + 1);
            match (&s.preset, &s.link) {
                (Some(p), None) if carausius_sim::presets::find(p).is_none() => {
                    return Err(format!("{at}: no preset {p}"));
                }
                (Some(_), None) | (None, Some(_)) => {}
                _ => return Err(format!("{at}: give either a preset or a link")),
            }
            if !(s.watch_at.is_finite() && s.watch_at >= 0.0) {
                return Err(format!("{at}: watch_at must be a time ≥ 0 s"));
            }
        }
        Ok(lesson)
    }

    /// The number of steps.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }
}

/// Every lesson file that reads; the others are left out (their tests say why).
pub fn lessons() -> Vec<Lesson> {
    FILES
        .iter()
        .filter_map(|(_, text)| Lesson::parse(text).ok())
        .collect()
}

/// The lesson with this id.
pub fn find(id: &str) -> Option<Lesson> {
    lessons().into_iter().find(|l| l.id == id)
}

impl Step {
    /// The command that sets up insect A's experiment.
    pub fn command(&self) -> Command {
        match (&self.preset, &self.link) {
            (Some(id), _) => Command::ApplyPreset { id: id.clone() },
            (None, link) => Command::OpenLink {
                link: link.clone().unwrap_or_default(),
            },
        }
    }

    /// Sets the step's experiment up: insect A, and insect B for a comparison (else none);
    /// both start at t = 0 on one clock.
    pub fn set_up(&self, a: &mut Session, b: &mut Option<Session>) {
        match (self.mystery(), &self.link) {
            (Some(m), Some(link)) => {
                let mut d = carausius_sim::link::decode(&crate::mystery::split(link).0);
                m.hide_in(&mut d.scenario);
                a.open(d);
            }
            _ => a.apply(self.command()),
        }
        *b = self.b.as_deref().map(|link| {
            let mut s = Session::from_link(link);
            crate::compare::follow_clock(a, &mut s);
            s
        });
    }

    /// The change the step's link hides, if it is a mystery insect ([`crate::mystery`]).
    pub fn mystery(&self) -> Option<&'static crate::mystery::Mystery> {
        self.link
            .as_deref()
            .and_then(|l| crate::mystery::split(l).1)
    }

    /// Whether the moment to watch has come at simulated time `t`.
    pub fn watching(&self, t: f64) -> bool {
        t >= self.watch_at
    }
}

/// Where a student is: a lesson and a step (0-based).
#[derive(Clone, Debug, PartialEq)]
pub struct Place {
    pub lesson: Lesson,
    pub step: usize,
}

impl Place {
    /// The place of a page's query (`lesson=ID&step=N`, N from 1; a step out of range is the
    /// nearest one), if it names a lesson.
    pub fn from_query(query: &str) -> Option<Place> {
        let get = |key: &str| {
            query
                .trim_start_matches('?')
                .split('&')
                .find_map(|kv| kv.strip_prefix(key)?.strip_prefix('='))
        };
        let lesson = find(get("lesson")?)?;
        let step = get("step")
            .and_then(|n| n.parse::<usize>().ok())
            .unwrap_or(1)
            .clamp(1, lesson.len())
            - 1;
        Some(Place { lesson, step })
    }

    /// The query of this place, `lesson=ID&step=N`.
    pub fn query(&self) -> String {
        format!("lesson={}&step={}", self.lesson.id, self.step + 1)
    }

    pub fn current(&self) -> &Step {
        &self.lesson.steps[self.step]
    }

    /// Moves by `by` steps (within the lesson); true if it moved.
    pub fn go(&mut self, by: isize) -> bool {
        let to = self
            .step
            .saturating_add_signed(by)
            .min(self.lesson.len() - 1);
        let moved = to != self.step;
        self.step = to;
        moved
    }

    /// "step 3 of 8".
    pub fn progress(&self) -> String {
        format!("step {} of {}", self.step + 1, self.lesson.len())
    }
}
