//! The teacher's guide (`guide.html` beside the page, `scripts/build-page.sh` writes it with
//! `cargo run -p carausius-session --bin guide`): what the page does, each lesson's goal and
//! duration, every link key and query parameter with its range, default and an example link,
//! all from their one home (the control table, the page's query keys, the lesson files), and a
//! worksheet per lesson that prints (its questions with space to answer, the step pattern of
//! each step's experiment).

use std::fmt::Write;

use carausius_sim::controls::{self, Control};
use carausius_sim::{Change, Hold, Intervention, LegId, Scenario, Terrain, link};

use crate::lesson::{self, Lesson};
use crate::page::QUERY;
use crate::{Command, Session};

/// Text made safe to stand in HTML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A scenario that sets control `c` to `v` (a value within its range, not its default), or
/// None for a control of the page only (not in the link).
pub fn with_control(c: &Control, v: f64) -> Option<Scenario> {
    let mut s = Scenario::default();
    match c.field {
        "" | "rate" => return None,
        "coordination.*.gain" => s.coordination.rule1.gain = v,
        "holds[].start" => s.holds.push(Hold {
            leg: LegId::R2,
            start: v,
            duration: 1.0,
        }),
        "holds[].duration" => s.holds.push(Hold {
            leg: LegId::R2,
            start: 4.0,
            duration: v,
        }),
        "timeline[].t" => s.timeline.push(Intervention {
            t: v,
            change: Change::Speed { speed: 80.0 },
        }),
        "terrain.x0" => {
            s.terrain = Terrain::Obstacle {
                x0: v,
                length: 20.0,
                height: 4.0,
            }
        }
        "terrain.length" => {
            s.terrain = Terrain::Obstacle {
                x0: 60.0,
                length: v,
                height: 4.0,
            }
        }
        "terrain.height" => {
            s.terrain = Terrain::Obstacle {
                x0: 60.0,
                length: 20.0,
                height: v,
            }
        }
        "terrain.depth" => {
            s.terrain = Terrain::Hole {
                x0: 60.0,
                length: 20.0,
                depth: v,
            }
        }
        "terrain.amplitude" | "terrain.wavelength" => {
            let (a, w) = if c.field == "terrain.amplitude" {
                (v, 40.0)
            } else {
                (1.0, v)
            };
            s.terrain = format!("rough:{a}:{w}:1").parse().ok()?;
        }
        field => {
            let d = link::decode(&format!("v2&{field}={v}"));
            if !d.warnings.is_empty() {
                return None;
            }
            s = d.scenario;
        }
    }
    Some(s)
}

/// A value to show control `c` at: above its default by a round amount, within its range.
pub fn example_value(c: &Control) -> f64 {
    let up = (c.range.1 - c.default).min(c.default.abs().max(10.0)) / 2.0;
    let v = ((c.default + up) / c.step).round() * c.step;
    match [v, c.default + c.step, c.default - c.step]
        .into_iter()
        .find(|v| c.contains(*v) && *v != c.default)
    {
        Some(v) => v,
        None => c.default,
    }
}

/// The guide, a whole HTML document; `page` is the page's address relative to it (`./`).
pub fn html(page: &str) -> String {
    let mut h = String::new();
    let lessons = lesson::lessons();
    let _ = write!(
        h,
        r#"<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>Carausius: a teacher's guide</title>
<link rel="icon" href="data:,">
<style>{STYLE}</style>
</head>
<body>
<header><h1>Carausius: a teacher's guide</h1>
<p><a href="{page}">Open the page</a> · <a href="{page}?projector">Open it for a projector</a></p></header>
<main>
<section aria-labelledby="about"><h2 id="about">What the page does</h2>
<p>A stick insect walks on the page in 3D beside its step pattern: the legs' swings over time. No part of it is programmed to walk in a gait. Each leg has its own step generator, and the legs shift each other's thresholds of lift-off and touchdown through Cruse's coordination rules (Müller-Wilm, Cruse, Dean et al. 1992). Students switch a rule off and watch the gait break, hold a leg, change the speed and see a slow wave gait turn into a tripod, drop an obstacle in its path, and compare two insects side by side. Every experiment is a link: what a student sets up, the link replays exactly.</p>
<p>Lessons lead through the paper step by step. Each step sets up an experiment, asks a question, names the moment to watch and, on request, what should have been seen. Print a lesson's worksheet from its card below (the browser's Print prints the worksheets only).</p>
</section>
<section aria-labelledby="lessons"><h2 id="lessons">Lessons</h2>
"#
    );
    for l in &lessons {
        lesson_card(&mut h, l, page);
    }
    h.push_str("</section>\n");
    query_table(&mut h, page);
    link_table(&mut h, page);
    mystery_table(&mut h, page);
    for l in &lessons {
        worksheet(&mut h, l);
    }
    h.push_str("</main>\n</body>\n</html>\n");
    h
}

fn lesson_card(h: &mut String, l: &Lesson, page: &str) {
    let _ = write!(
        h,
        r##"<article class="lesson"><h3>{}</h3>
<p><strong>Goal:</strong> {}</p>
<p>About {} minutes · {} steps · <a href="{page}?lesson={}&amp;step=1">open it</a> · <a href="#worksheet-{}">its worksheet</a></p>
<ol>
"##,
        esc(&l.title),
        esc(&l.goal),
        l.minutes,
        l.len(),
        esc(&l.id),
        esc(&l.id)
    );
    for (k, s) in l.steps.iter().enumerate() {
        let _ = writeln!(
            h,
            r#"<li><a href="{page}?lesson={}&amp;step={}">{}</a>: {}</li>"#,
            esc(&l.id),
            k + 1,
            esc(&s.title),
            esc(&s.question)
        );
    }
    h.push_str("</ol></article>\n");
}

fn query_table(h: &mut String, page: &str) {
    h.push_str(
        r#"<section aria-labelledby="query"><h2 id="query">Query parameters</h2>
<p>After the page's address and a <code>?</code>, joined by <code>&amp;</code>; the experiment itself follows the <code>#</code>.</p>
<table><thead><tr><th scope="col">parameter</th><th scope="col">what it does</th><th scope="col">example</th></tr></thead><tbody>
"#,
    );
    for q in QUERY {
        let link = format!("{page}?{}", q.example);
        let _ = writeln!(
            h,
            r#"<tr><td><code>{}</code></td><td>{}</td><td><a href="{}">{}</a></td></tr>"#,
            esc(q.form),
            esc(q.does),
            esc(&link),
            esc(&link)
        );
    }
    h.push_str("</tbody></table></section>\n");
}

fn link_table(h: &mut String, page: &str) {
    h.push_str(
        r#"<section aria-labelledby="keys"><h2 id="keys">Link keys</h2>
<p>The experiment after the page's <code>#</code>: <code>v2</code>, then <code>&amp;KEY=VALUE</code> for each setting that is not the default. A value out of range is moved into it, and the page says so.</p>
<table><thead><tr><th scope="col">setting</th><th scope="col">key</th><th scope="col">range</th><th scope="col">default</th><th scope="col">example link</th></tr></thead><tbody>
"#,
    );
    for c in controls::ALL {
        let key = if c.key.is_empty() { c.field } else { c.key };
        let example =
            with_control(c, example_value(c)).map(|s| format!("{page}#{}", link::encode(&s)));
        let example = example.map_or("the page only (not in the link)".to_string(), |l| {
            format!(r#"<a href="{}">{}</a>"#, esc(&l), esc(&l))
        });
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td><code>{}</code></td><td>{} to {} {}</td><td>{} {}</td><td>{example}</td></tr>",
            esc(c.label),
            esc(key),
            c.range.0,
            c.range.1,
            esc(c.unit),
            c.default,
            esc(c.unit)
        );
    }
    for s in controls::SWITCHES {
        let _ = writeln!(
            h,
            r#"<tr><td>{} ({})</td><td><code>{}</code></td><td>on, off</td><td>on</td><td><a href="{page}#v2&amp;{}=off">{page}#v2&amp;{}=off</a></td></tr>"#,
            esc(s.label),
            esc(s.title),
            esc(s.key),
            esc(s.key),
            esc(s.key)
        );
    }
    h.push_str("</tbody></table></section>\n");
}

fn mystery_table(h: &mut String, page: &str) {
    let _ = write!(
        h,
        r#"<section aria-labelledby="mystery"><h2 id="mystery">Mystery insects</h2>
<p>A link can hide one change from the students: the insect walks with it, but the controls and the page's link do not show it. The students watch the step pattern, the 3D view and the explanations, name the change in the page's mystery panel, and are told whether they are right. Add <code>&amp;{}=TOKEN</code> to any experiment's link:</p>
<table><thead><tr><th scope="col">the hidden change</th><th scope="col">token</th><th scope="col">on the default walk at 20 mm/s</th></tr></thead><tbody>
"#,
        crate::mystery::KEY
    );
    for m in &crate::mystery::MYSTERIES {
        let link = format!("{page}#v2&s=20&{}={}", crate::mystery::KEY, m.token());
        let _ = writeln!(
            h,
            r#"<tr><td>{}</td><td><code>{}</code></td><td><a href="{}">{}</a></td></tr>"#,
            esc(m.answer),
            m.token(),
            esc(&link),
            esc(&link)
        );
    }
    h.push_str(
        "</tbody></table></section>
",
    );
}

fn worksheet(h: &mut String, l: &Lesson) {
    let _ = write!(
        h,
        r#"<section class="worksheet" id="worksheet-{}" aria-labelledby="ws-{}"><h2 id="ws-{}">Worksheet: {}</h2>
<p class="name">Name: <span class="line"></span> Date: <span class="line short"></span></p>
"#,
        esc(&l.id),
        esc(&l.id),
        esc(&l.id),
        esc(&l.title)
    );
    for (k, step) in l.steps.iter().enumerate() {
        let mut a = Session::new();
        let mut b = None;
        step.set_up(&mut a, &mut b);
        a.apply(Command::Pause);
        a.fast_forward((step.watch_at + 4.0).max(8.0));
        let _ = write!(
            h,
            r#"<div class="question"><h3>{}. {}</h3><p>{}</p>
<figure><div class="figure plot" role="img" aria-label="the step pattern of step {}">{}</div><figcaption>The legs on the ground (black) over the last seconds to t = {:.0} s of this step's experiment.</figcaption></figure>
<div class="answer"></div></div>
"#,
            k + 1,
            esc(&step.title),
            esc(&step.question),
            k + 1,
            carausius_plot::podogram(
                a.window_samples(),
                &carausius_plot::Figure::new(
                    720.0,
                    200.0,
                    "Step pattern: a bar while a foot is on the ground"
                )
            ),
            a.sim().t,
        );
    }
    h.push_str("</section>\n");
}

const STYLE: &str = "body{font:16px/1.45 system-ui,sans-serif;max-width:62rem;margin:0 auto;padding:1rem;color:#111;background:#fff}
table{border-collapse:collapse;width:100%;font-size:.9rem}th,td{border:1px solid #bbb;padding:.25rem .4rem;text-align:left;vertical-align:top}
td a{word-break:break-all}.lesson{border:1px solid #ccc;border-radius:6px;padding:.2rem 1rem;margin:.8rem 0}
.worksheet{border-top:3px solid #333;margin-top:2rem}.figure svg{max-width:100%;height:auto}
.answer{min-height:7rem;border:1px solid #999;border-radius:4px;margin:.4rem 0 1rem}
.line{display:inline-block;width:18rem;border-bottom:1px solid #333}.line.short{width:8rem}
figcaption{font-size:.85rem;color:#333}
@media print{header,main>section:not(.worksheet){display:none}.worksheet{border:0;margin:0;break-before:page}
.question{break-inside:avoid}.answer{min-height:9rem}a{color:inherit;text-decoration:none}}";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_control_s_example_link_opens_with_its_value() {
        for c in controls::ALL {
            let v = example_value(c);
            assert!(c.contains(v) && v != c.default, "{}: {v}", c.label);
            let Some(s) = with_control(c, v) else {
                assert_eq!(
                    c.field, "rate",
                    "only the playback rate is the page's alone"
                );
                continue;
            };
            let d = link::decode(&link::encode(&s));
            assert!(d.warnings.is_empty(), "{}: {:?}", c.label, d.warnings);
            assert_ne!(
                d.scenario,
                Scenario::default(),
                "{}: the link changes it",
                c.label
            );
            assert_eq!(d.scenario, s, "{}", c.label);
        }
    }
}
