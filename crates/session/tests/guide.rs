//! The teacher's guide lists every control with the control table's range and default, every
//! query parameter the page reads, and each lesson with its goal, duration and worksheet.

use carausius_session::{guide, lesson, page};
use carausius_sim::controls;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// The row of the guide's link table that names setting `label`.
fn row<'a>(html: &'a str, label: &str) -> &'a str {
    html.split("<tr>")
        .find(|r| {
            r.starts_with(&format!("<td>{label}</td>")) || r.starts_with(&format!("<td>{label} ("))
        })
        .unwrap_or_else(|| panic!("no row for {label}"))
}

#[test]
fn every_control_is_listed_with_the_table_s_range_and_default() {
    let html = guide::html("./");
    for c in controls::ALL {
        let r = row(&html, c.label);
        let range = format!("<td>{} to {} {}</td>", c.range.0, c.range.1, c.unit);
        assert!(r.contains(&range), "{}: {r}", c.label);
        assert!(
            r.contains(&format!("<td>{} {}</td>", c.default, c.unit)),
            "{}: {r}",
            c.label
        );
        let key = if c.key.is_empty() { c.field } else { c.key };
        assert!(
            r.contains(&format!("<code>{key}</code>")),
            "{}: {r}",
            c.label
        );
    }
    for s in controls::SWITCHES {
        assert!(row(&html, s.label).contains(&format!("<code>{}</code>", s.key)));
    }
    for q in page::QUERY {
        let form = q.form.replace('&', "&amp;");
        assert!(
            html.contains(&format!("<td><code>{form}</code></td>")),
            "{form}"
        );
    }
}

#[test]
fn each_lesson_has_its_goal_duration_and_a_worksheet_with_room_to_answer() {
    let html = guide::html("./");
    for l in lesson::lessons() {
        assert!(html.contains(&format!("About {} minutes · {} steps", l.minutes, l.len())));
        let sheet = html
            .split(&format!(r#"id="worksheet-{}""#, l.id))
            .nth(1)
            .and_then(|s| s.split("</section>").next())
            .expect("a worksheet");
        assert_eq!(sheet.matches(r#"class="answer""#).count(), l.len());
        assert_eq!(
            sheet.matches("<svg").count(),
            l.len(),
            "a step pattern per step"
        );
        for step in &l.steps {
            let question = step.question.replace('&', "&amp;").replace('"', "&quot;");
            assert!(sheet.contains(&question.replace('<', "&lt;").replace('>', "&gt;")));
        }
    }
}
