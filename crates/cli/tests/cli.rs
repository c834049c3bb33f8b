//! The `carausius` binary as a user runs it.

use std::process::Output;

mod support;
use support::carausius;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("carausius-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn run_writes_a_csv_with_the_documented_columns() {
    let dir = temp_dir("csv");
    let csv = dir.join("run.csv");
    let o = carausius(&[
        "run",
        "--speed",
        "40",
        "--duration",
        "2",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..5], &["t", "body_x", "body_z", "pitch", "roll"]);
    for leg in ["L1", "L2", "L3", "R1", "R2", "R3"] {
        for col in [
            "state", "contact", "x", "y", "z", "wx", "wz", "alpha", "beta", "gamma",
        ] {
            let name = format!("{leg}_{col}");
            assert!(header.contains(&name.as_str()), "column {name}");
        }
    }
    let legs_in_order: Vec<&&str> = header.iter().filter(|h| h.ends_with("_state")).collect();
    assert_eq!(
        legs_in_order,
        [
            &"L1_state",
            &"L2_state",
            &"L3_state",
            &"R1_state",
            &"R2_state",
            &"R3_state"
        ]
    );
    // Default sample interval 0.01 s: 2 s give 201 rows.
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 201);
    let last: Vec<&str> = rows[200].split(',').collect();
    assert_eq!(last.len(), header.len());
    assert_eq!(last[0].parse::<f64>().unwrap(), 2.0);
    let state = header.iter().position(|h| *h == "R2_state").unwrap();
    assert!(
        rows.iter()
            .all(|r| matches!(r.split(',').nth(state), Some("1") | Some("-1")))
    );
}

#[test]
fn summary_prints_gait_metrics_as_json_and_flags_change_the_run() {
    let fast = carausius(&["run", "--speed", "100", "--duration", "12", "--summary"]);
    assert!(fast.status.success(), "{}", stderr(&fast));
    let m: serde_json::Value = serde_json::from_slice(&fast.stdout).unwrap();
    assert!(m["tcs"].as_f64().unwrap() >= 0.7);
    assert_eq!(m["gait"], "tripod");
    assert_eq!(m["legs"].as_array().unwrap().len(), 6);
    let slow = carausius(&[
        "run",
        "--speed",
        "10",
        "--duration",
        "12",
        "--summary",
        "--rules",
        "none",
    ]);
    let s: serde_json::Value = serde_json::from_slice(&slow.stdout).unwrap();
    assert!(s["tcs"].as_f64().unwrap() < m["tcs"].as_f64().unwrap());
}

#[test]
fn the_load_flag_switches_the_load_condition_and_is_in_the_link_and_the_help() {
    // Rule 1 off at 20 mm/s: legs are held by their load (the rule1-off preset's test asserts
    // holds within 10 s on seeds 0–19), and with the load condition off none are.
    let holds = |load: &str| {
        let o = carausius(&[
            "run",
            "--speed",
            "20",
            "--duration",
            "12",
            "--rules",
            "2,3,4",
            "--load",
            load,
            "--summary",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let m: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        m["load_holds"].as_u64().unwrap()
    };
    assert!(holds("on") > 0);
    assert_eq!(holds("off"), 0);
    let link = carausius(&["link", "--speed", "20", "--rules", "2,3,4", "--load", "off"]);
    assert_eq!(
        String::from_utf8_lossy(&link.stdout).trim(),
        "#v2&s=20&off=1&load=off"
    );
    let link = carausius(&["link", "--load", "on", "--at", "3:load=off"]);
    assert_eq!(
        String::from_utf8_lossy(&link.stdout).trim(),
        "#v2&at=3:load=off"
    );
    let help = carausius(&["run", "--help"]);
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(
        help.contains("--load <on|off>") && help.contains("Bässler 1977"),
        "{help}"
    );
    let bad = carausius(&["run", "--load", "maybe"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("--load") && stderr(&bad).contains("on or off"));
}

#[test]
fn scenario_files_are_read_and_flags_override_them() {
    let dir = temp_dir("scenario");
    let file = dir.join("s.json");
    std::fs::write(&file, r#"{"speed": 100, "duration": 1, "terrain": {"kind": "obstacle", "x0": 30, "length": 20, "height": 4}}"#).unwrap();
    let csv = dir.join("out.csv");
    let o = carausius(&[
        "run",
        "--scenario",
        file.to_str().unwrap(),
        "--speed",
        "10",
        "--csv",
        csv.to_str().unwrap(),
        "--sample",
        "0.5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let last = text.lines().last().unwrap();
    let body_x: f64 = last.split(',').nth(1).unwrap().parse().unwrap();
    assert!(
        (body_x - 10.0).abs() < 1e-9,
        "1 s at the flag's 10 mm/s, not the file's 100: {body_x}"
    );
}

#[test]
fn svg_dir_gets_the_figures() {
    let dir = temp_dir("svg");
    let o = carausius(&[
        "run",
        "--duration",
        "3",
        "--hold",
        "R2:1.0:0.5",
        "--svg-dir",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "step_pattern.svg",
        "podogram.svg",
        "tarsus_path_R1.svg",
        "tarsus_world_R1.svg",
        "joint_angles_L3.svg",
    ] {
        let svg = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{f}"
        );
    }
}

#[test]
fn bad_input_gives_one_line_naming_the_flag_and_exit_2() {
    let cases: &[(&[&str], &str)] = &[
        (&["run", "--speed", "400"], "--speed"),
        (&["run", "--speed", "fast"], "--speed"),
        (&["run", "--duration", "-1"], "--duration"),
        (&["run", "--hold", "R9:1:1"], "--hold"),
        (&["run", "--terrain", "obstacle:10:20:99"], "--terrain"),
        (&["run", "--terrain", "lava"], "--terrain"),
        (&["run", "--rules", "1,7"], "--rules"),
        (&["run", "--start", "sideways"], "--start"),
        (&["run", "--load", "maybe"], "--load"),
        (&["run", "--sample", "0"], "--sample"),
        (&["run", "--scenario", "/nonexistent/x.json"], "--scenario"),
        (&["run", "--bogus"], "--bogus"),
    ];
    for (args, flag) in cases {
        let o = carausius(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = stderr(&o);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
        assert!(!err.contains("panicked"));
    }
    // A range names the range.
    assert!(stderr(&carausius(&["run", "--speed", "400"])).contains("between 0 and 100"));
}

#[test]
fn a_scenario_file_out_of_range_names_the_field() {
    let dir = temp_dir("bad");
    let file = dir.join("s.json");
    std::fs::write(
        &file,
        r#"{"coordination": {"rule1": {"enabled": true, "gain": 9}}}"#,
    )
    .unwrap();
    let o = carausius(&["run", "--scenario", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("coordination.rule1.gain"),
        "{}",
        stderr(&o)
    );
    std::fs::write(&file, "{not json").unwrap();
    let o = carausius(&["run", "--scenario", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o).trim_end().lines().count(), 1);
}

#[test]
fn sweep_writes_a_row_per_run_in_order_and_a_figure() {
    let dir = temp_dir("sweep");
    let (csv, svg) = (dir.join("s.csv"), dir.join("s.svg"));
    let o = carausius(&[
        "sweep",
        "--speeds",
        "20:100:3",
        "--vary",
        "gain:2:0:0.5:2",
        "--duration",
        "8",
        "--settle",
        "3",
        "--out",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 6);
    for (i, r) in rows.iter().enumerate() {
        assert!(
            r.starts_with(&format!("{i},\"v2&")),
            "row {i} in order: {r}"
        );
    }
    // The link in each row opens the same run: the sweep's speed and gain are in it.
    assert!(rows[5].contains("s=100") && rows[5].contains("g2=0.5"));
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let tcs = header.iter().position(|h| *h == "tcs").unwrap();
    let value = |r: &str| r.split(',').nth(tcs).unwrap().parse::<f64>().unwrap();
    assert!(value(rows[4]) > value(rows[0]), "TCS rises with speed");
    let figure = std::fs::read_to_string(&svg).unwrap();
    assert!(figure.starts_with("<svg") && figure.matches("<circle").count() >= 18);
}

#[test]
fn sweep_rejects_bad_axes_with_one_line() {
    for args in [
        &["sweep", "--speeds", "10:300:5"][..],
        &["sweep", "--speeds", "10:20"][..],
        &["sweep", "--vary", "gain:9:0:1:3"][..],
        &["sweep", "--vary", "colour:red"][..],
    ] {
        let o = carausius(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert_eq!(stderr(&o).trim_end().lines().count(), 1, "{args:?}");
    }
}

#[test]
fn either_side_of_a_comparison_link_runs() {
    let (a, b) = ("v2&s=60", "v2&s=60&off=1,1c");
    let both = format!("http://127.0.0.1:8080/#{a}&vs&{b}");
    let run = |args: &[&str]| {
        let o = carausius(&[&["run", "--duration", "12", "--summary"], args].concat());
        assert!(o.status.success(), "{}", stderr(&o));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let (side_a, side_b) = (
        run(&["--url", &both, "--side", "a"]),
        run(&["--url", &both, "--side", "b"]),
    );
    assert_eq!(side_a, run(&["--url", a]), "side a is A's link");
    assert_eq!(side_b, run(&["--url", b]), "side b is B's link");
    assert_ne!(side_a, side_b);
    assert_eq!(run(&["--url", &both]), side_a, "a by default");
    let o = carausius(&["run", "--url", &both, "--side", "c"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// The fingerprint `run` prints is digested from the run itself (no second run): it equals the
/// fingerprint of the scenario computed on its own, with and without the other outputs, for a
/// run longer than the fingerprint, one shorter than it, and one whose last intervention
/// comes so late that the fingerprint covers time after the run's end.
#[test]
fn run_prints_the_fingerprint_of_its_own_run() {
    let cases: [&[&str]; 4] = [
        &["--duration", "30", "--speed", "55", "--seed", "3"],
        &["--duration", "4", "--start", "random", "--seed", "9"],
        &["--duration", "12", "--at", "9:s=70", "--hold", "R2:2:0.5"],
        &[
            "--duration",
            "20",
            "--terrain",
            "rough:2",
            "--at",
            "3:off=1",
        ],
    ];
    let fingerprints = |out: &str| -> Vec<String> {
        out.split_whitespace()
            .filter(|w| w.len() == 16 && w.chars().all(|c| c.is_ascii_hexdigit()))
            .map(str::to_string)
            .collect()
    };
    for case in cases {
        // Only the fingerprint: one run of just the covered seconds.
        let alone = carausius(&[&["run", "--fingerprint"], case].concat());
        assert!(alone.status.success(), "{}", stderr(&alone));
        let expected = String::from_utf8_lossy(&alone.stdout).trim().to_string();
        assert_eq!(fingerprints(&expected), [expected.as_str()], "{case:?}");
        // The whole run, with its summary: the same fingerprint, on stdout and in the summary
        // line.
        let with_summary = carausius(&[&["run", "--fingerprint", "--summary"], case].concat());
        assert!(with_summary.status.success(), "{}", stderr(&with_summary));
        let out = String::from_utf8_lossy(&with_summary.stdout);
        assert_eq!(out.lines().next(), Some(expected.as_str()), "{case:?}");
        let plain = carausius(&[&["run"], case].concat());
        assert!(plain.status.success(), "{}", stderr(&plain));
        assert_eq!(
            fingerprints(&stderr(&plain)),
            [expected.as_str()],
            "{case:?}"
        );
    }
}
