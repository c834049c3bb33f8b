//! Grids of runs: one experiment at every walking speed of a list, crossed with further axes
//! (a rule path's gain, the seed, the terrain, the start posture), run in parallel over all
//! cores and handed on in the grid's order. The CLI's `sweep` writes them as CSV; Python's
//! `carausius.sweep` gathers them into a table, on one machine or in chunks on a cluster.
//!
//! A grid's runs are numbered speed first, then each axis in the order given, the last axis
//! fastest: run `i` of a grid is the same run wherever and however the grid is split.

use std::collections::BTreeMap;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use carausius_sim::coordination::PathId;
use carausius_sim::sweep::{self, SweepRun};
use carausius_sim::{GaitMetrics, LegId, Scenario, StartPosture, Terrain, controls};

/// Most values one axis may take (the CLI's `FROM:TO:COUNT` and Python's lists alike).
pub const MAX_VALUES: usize = 10_000;

/// One axis of a grid besides walking speed.
#[derive(Clone, Debug, PartialEq)]
pub enum Axis {
    /// A rule path's gain.
    Gain { path: PathId, values: Vec<f64> },
    /// The seed of the run (and of rough ground).
    Seed { values: Vec<u64> },
    /// The terrain, with the text it was given as.
    Terrain { values: Vec<(String, Terrain)> },
    /// The start posture, with its text.
    Start { values: Vec<(String, StartPosture)> },
}

/// A value of an axis, for a table's column.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Number(f64),
    Whole(u64),
    Text(String),
}

fn count_ok(n: usize, what: &str) -> Result<(), String> {
    if (1..=MAX_VALUES).contains(&n) {
        Ok(())
    } else {
        Err(format!("{what}: COUNT must be between 1 and {MAX_VALUES}"))
    }
}

/// `FROM:TO:COUNT`: COUNT evenly spaced values.
fn range(text: &str, what: &str) -> Result<Vec<f64>, String> {
    let n: Vec<&str> = text.split(':').collect();
    let [from, to, count] = n[..] else {
        return Err(format!("{what} must be FROM:TO:COUNT"));
    };
    let num = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
    let (Some(from), Some(to), Ok(count)) = (num(from), num(to), count.parse::<usize>()) else {
        return Err(format!("{what} must be FROM:TO:COUNT with numbers"));
    };
    count_ok(count, what)?;
    Ok((0..count)
        .map(|i| {
            if count == 1 {
                from
            } else {
                from + (to - from) * i as f64 / (count - 1) as f64
            }
        })
        .collect())
}

/// The walking speeds of a grid, each within the speed's range.
pub fn check_speeds(speeds: &[f64]) -> Result<(), String> {
    count_ok(speeds.len(), "speeds")?;
    match speeds.iter().find(|s| !controls::SPEED.contains(**s)) {
        Some(bad) => Err(format!(
            "speeds: {bad} is not {}",
            controls::SPEED.allowed()
        )),
        None => Ok(()),
    }
}

/// Walking speeds from their text, `FROM:TO:COUNT` (mm/s).
pub fn speeds(text: &str) -> Result<Vec<f64>, String> {
    let v = range(text, "speeds")?;
    check_speeds(&v)?;
    Ok(v)
}

impl Axis {
    /// A gain axis: `path` a rule path's key, every value within the gain's range.
    pub fn gain(path: &str, values: Vec<f64>) -> Result<Axis, String> {
        let path = PathId::parse(path.trim())
            .ok_or_else(|| format!("vary gain: PATH must be one of {}", PathId::keys_text()))?;
        count_ok(values.len(), "vary gain")?;
        let gain = controls::GAIN;
        if values.iter().any(|g| !gain.contains(*g)) {
            return Err(format!("vary gain: gains must be {}", gain.allowed()));
        }
        Ok(Axis::Gain { path, values })
    }

    /// A seed axis.
    pub fn seeds(values: Vec<u64>) -> Result<Axis, String> {
        count_ok(values.len(), "vary seed")?;
        Ok(Axis::Seed { values })
    }

    /// A terrain axis from the terrains' text forms (as `--terrain`: `flat`, `rough:1`, …).
    pub fn terrains<S: AsRef<str>>(texts: &[S]) -> Result<Axis, String> {
        count_ok(texts.len(), "vary terrain")?;
        let values = texts
            .iter()
            .map(|t| {
                let t = t.as_ref().trim();
                let v: Terrain = t.parse()?;
                carausius_sim::scenario::check_terrain(&v).map_err(|e| e.to_string())?;
                Ok((t.to_string(), v))
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(Axis::Terrain { values })
    }

    /// A start axis from the postures' text forms (`default`, `random`, …).
    pub fn starts<S: AsRef<str>>(texts: &[S]) -> Result<Axis, String> {
        count_ok(texts.len(), "vary start")?;
        let values = texts
            .iter()
            .map(|t| {
                let t = t.as_ref().trim();
                Ok((t.to_string(), t.parse::<StartPosture>()?))
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(Axis::Start { values })
    }

    /// How many values.
    pub fn len(&self) -> usize {
        match self {
            Axis::Gain { values, .. } => values.len(),
            Axis::Seed { values } => values.len(),
            Axis::Terrain { values } => values.len(),
            Axis::Start { values } => values.len(),
        }
    }

    /// Never: an axis has at least one value.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The name of the axis's column in a table: `gain1c`, `seed`, `terrain`, `start`.
    pub fn name(&self) -> String {
        match self {
            Axis::Gain { path, .. } => format!("gain{path}"),
            Axis::Seed { .. } => "seed".into(),
            Axis::Terrain { .. } => "terrain".into(),
            Axis::Start { .. } => "start".into(),
        }
    }

    /// Value `i`, for a table.
    pub fn value(&self, i: usize) -> Value {
        match self {
            Axis::Gain { values, .. } => Value::Number(values[i]),
            Axis::Seed { values } => Value::Whole(values[i]),
            Axis::Terrain { values } => Value::Text(values[i].0.clone()),
            Axis::Start { values } => Value::Text(values[i].0.clone()),
        }
    }

    /// Applies value `i` to `s`; returns its label (`g1=0.5`, `seed=3`, `rough:1`,
    /// `start=random`).
    fn apply(&self, i: usize, s: &mut Scenario) -> String {
        match self {
            Axis::Gain { path, values } => {
                s.coordination.path_mut(*path).gain = values[i];
                format!("g{path}={}", values[i])
            }
            Axis::Seed { values } => {
                s.seed = values[i];
                if let Terrain::Rough { seed, .. } = &mut s.terrain {
                    *seed = values[i];
                }
                format!("seed={}", values[i])
            }
            Axis::Terrain { values } => {
                s.terrain = values[i].1.clone();
                values[i].0.clone()
            }
            Axis::Start { values } => {
                s.start = values[i].1.clone();
                format!("start={}", values[i].0)
            }
        }
    }
}

impl std::str::FromStr for Axis {
    type Err = String;

    /// The CLI's text: `gain:PATH:FROM:TO:COUNT`, `seed:FIRST:COUNT`, `terrain:T1,T2,…` or
    /// `start:P1,P2,…`.
    fn from_str(text: &str) -> Result<Axis, String> {
        let (axis, rest) = text.split_once(':').unwrap_or((text, ""));
        match axis {
            "gain" => {
                let (path, r) = rest.split_once(':').ok_or("vary gain:PATH:FROM:TO:COUNT")?;
                Axis::gain(path, range(r, "vary gain")?)
            }
            "seed" => {
                let (first, count) = rest.split_once(':').ok_or("vary seed:FIRST:COUNT")?;
                let (Ok(first), Ok(count)) = (first.parse::<u64>(), count.parse::<usize>()) else {
                    return Err("vary seed:FIRST:COUNT with whole numbers".into());
                };
                count_ok(count, "vary seed")?;
                Axis::seeds((first..first.saturating_add(count as u64)).collect())
            }
            "terrain" => Axis::terrains(&rest.split(',').collect::<Vec<_>>()),
            "start" => Axis::starts(&rest.split(',').collect::<Vec<_>>()),
            _ => Err(
                "vary must be gain:PATH:FROM:TO:COUNT, seed:FIRST:COUNT, terrain:T1,T2,… or start:P1,P2,…"
                    .into(),
            ),
        }
    }
}

/// A grid: one experiment at each speed, crossed with each axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// The experiment every run starts from (its duration is each run's).
    pub base: Scenario,
    /// Walking speeds, mm/s.
    pub speeds: Vec<f64>,
    pub axes: Vec<Axis>,
    /// Start of the window each run's metrics are measured over, s (at most the duration).
    pub settle: f64,
}

/// One finished run of a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Its number in the grid.
    pub run: usize,
    pub speed: f64,
    /// Its value of each axis, by index.
    pub values: Vec<usize>,
    /// Each axis's label joined by spaces (the CSV's `vary`).
    pub label: String,
    /// The run's link: the experiment, at its speed and values.
    pub link: String,
    pub metrics: Result<GaitMetrics, String>,
}

impl Grid {
    /// How many runs.
    pub fn len(&self) -> usize {
        self.axes.iter().map(Axis::len).product::<usize>() * self.speeds.len()
    }

    /// True for a grid without runs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Runs of each speed.
    pub fn per_speed(&self) -> usize {
        self.axes.iter().map(Axis::len).product()
    }

    /// The speed's index and each axis's value index of run `i`.
    pub fn place(&self, i: usize) -> (usize, Vec<usize>) {
        let mut values = vec![0; self.axes.len()];
        let mut rest = i;
        for (k, a) in self.axes.iter().enumerate().rev() {
            values[k] = rest % a.len();
            rest /= a.len();
        }
        (rest, values)
    }

    /// Runs run `i` of the grid.
    pub fn run(&self, i: usize) -> Row {
        let (speed_index, values) = self.place(i);
        let mut s = self.base.clone();
        let labels: Vec<String> = self
            .axes
            .iter()
            .zip(&values)
            .map(|(a, &v)| a.apply(v, &mut s))
            .collect();
        let speed = self.speeds[speed_index];
        let settle = self.settle.min(s.duration);
        let metrics = SweepRun::run(&s, speed, settle).map_err(|e| e.to_string());
        Row {
            run: i,
            speed,
            values,
            label: labels.join(" "),
            link: carausius_sim::link::encode(&sweep::at_speed(&s, speed)),
            metrics,
        }
    }

    /// Runs the runs `runs` of the grid on `threads` threads, each taking the next run in the
    /// grid's order, and hands each row to `row` in that order on the calling thread (holding
    /// back only the few that finish early, so memory does not grow with the grid). `done`
    /// counts the runs finished; once `stop` is set no further run starts.
    pub fn run_all(
        &self,
        runs: Range<usize>,
        threads: usize,
        done: &AtomicUsize,
        stop: &AtomicBool,
        mut row: impl FnMut(Row),
    ) {
        let runs = runs.start.min(self.len())..runs.end.min(self.len());
        let threads = threads.max(1).min(runs.len().max(1));
        let (tx, rx) = std::sync::mpsc::sync_channel::<Row>(64);
        let next_run = AtomicUsize::new(runs.start);
        std::thread::scope(|scope| {
            for _ in 0..threads {
                let tx = tx.clone();
                let next_run = &next_run;
                let end = runs.end;
                scope.spawn(move || {
                    while !stop.load(Ordering::Relaxed) {
                        let i = next_run.fetch_add(1, Ordering::Relaxed);
                        if i >= end || tx.send(self.run(i)).is_err() {
                            break;
                        }
                    }
                });
            }
            drop(tx);
            let mut pending = BTreeMap::new();
            let mut next = runs.start;
            for r in rx {
                done.fetch_add(1, Ordering::Relaxed);
                pending.insert(r.run, r);
                while let Some(r) = pending.remove(&next) {
                    row(r);
                    next += 1;
                }
            }
        });
    }
}

/// Threads for `runs` runs: `jobs` if given (and not 0), else one per core.
pub fn threads(jobs: Option<usize>, runs: usize) -> usize {
    jobs.filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .min(runs.max(1))
}

/// The names of a row's measures, in the order of [`measures`] (the CSV's columns after
/// `vary`, and Python's).
pub fn measure_names() -> Vec<String> {
    let mut h: Vec<String> = [
        "gait",
        "swing_duration",
        "stance_duration",
        "period",
        "tcs",
        "legs_in_swing_mean",
        "legs_in_swing_max",
        "min_stability_margin",
    ]
    .map(String::from)
    .to_vec();
    for leg in LegId::ALL {
        h.push(format!("phase_{leg}"));
    }
    h.extend(
        [
            "steps_to_recovery",
            "time_unsupported",
            "support_losses",
            "load_holds",
        ]
        .map(String::from),
    );
    h
}

/// A run's measures in the order of [`measure_names`]: numbers, the gait's name, and `None`
/// for a recovery that never came.
pub fn measures(m: &GaitMetrics) -> Vec<Value> {
    let mean: f64 = m
        .legs_in_swing
        .iter()
        .enumerate()
        .map(|(k, f)| k as f64 * f)
        .sum();
    let mut v = vec![
        Value::Text(m.gait.to_string()),
        Value::Number(m.swing_duration),
        Value::Number(m.stance_duration),
        Value::Number(m.period),
        Value::Number(m.tcs),
        Value::Number(mean),
        Value::Whole(m.max_legs_in_swing as u64),
        Value::Number(m.min_stability_margin),
    ];
    v.extend(m.legs.iter().map(|l| Value::Number(l.phase)));
    v.push(
        m.steps_to_recovery
            .map_or(Value::Number(f64::NAN), |n| Value::Whole(n as u64)),
    );
    v.push(Value::Number(m.time_unsupported));
    v.push(Value::Whole(m.support_losses as u64));
    v.push(Value::Whole(m.load_holds as u64));
    v
}

/// The CSV header of a grid's rows.
pub fn csv_header() -> String {
    format!("run,link,speed,vary,{},error\n", measure_names().join(","))
}

/// One row of the CSV.
pub fn csv_row(r: &Row) -> String {
    let quote = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
    let mut line = format!(
        "{},{},{},{}",
        r.run,
        quote(&r.link),
        r.speed,
        quote(&r.label)
    );
    match &r.metrics {
        Ok(m) => {
            for v in measures(m) {
                line.push(',');
                match v {
                    Value::Number(x) if x.is_nan() => {}
                    Value::Number(x) => line.push_str(&x.to_string()),
                    Value::Whole(x) => line.push_str(&x.to_string()),
                    Value::Text(t) => line.push_str(&t),
                }
            }
            line.push_str(",\n");
        }
        Err(e) => {
            line.push_str(&",".repeat(measure_names().len()));
            line.push_str(&format!(",{}\n", quote(e)));
        }
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(axes: Vec<Axis>) -> Grid {
        Grid {
            base: Scenario {
                duration: 2.0,
                ..Scenario::default()
            },
            speeds: vec![20.0, 60.0],
            axes,
            settle: 0.5,
        }
    }

    /// Axes read from the CLI's text, and each bad form is refused with a message naming it.
    #[test]
    fn axes_read_their_text_and_name_bad_values() {
        assert_eq!(
            "gain:1c:0:1:3".parse::<Axis>().unwrap(),
            Axis::Gain {
                path: PathId::Rule1Contra,
                values: vec![0.0, 0.5, 1.0]
            }
        );
        assert_eq!("seed:4:2".parse::<Axis>().unwrap().len(), 2);
        assert_eq!("terrain:flat,rough:1".parse::<Axis>().unwrap().len(), 2);
        assert_eq!("start:default,random".parse::<Axis>().unwrap().len(), 2);
        for (bad, says) in [
            ("gain:9:0:1:3", "PATH must be one of"),
            ("gain:1:0:9:3", "gains must be between"),
            ("seed:1:0", "COUNT must be between"),
            ("terrain:lava", "terrain"),
            ("start:sideways", "start must be"),
            ("colour:red", "vary must be"),
        ] {
            let e = bad.parse::<Axis>().unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
        assert!(
            speeds("10:400:3")
                .unwrap_err()
                .contains("is not between 0 and 100")
        );
    }

    /// Run `i` is speed-major, the last axis fastest, and the runs come in the grid's order
    /// whatever the threads and however the grid is split.
    #[test]
    fn runs_come_in_grid_order_and_split_anywhere() {
        let g = grid(vec![
            Axis::seeds(vec![1, 2]).unwrap(),
            "gain:2:0:1:3".parse().unwrap(),
        ]);
        assert_eq!(g.len(), 12);
        assert_eq!(g.place(7), (1, vec![0, 1]));
        let all = |runs: Range<usize>, threads| {
            let mut rows = Vec::new();
            g.run_all(
                runs,
                threads,
                &AtomicUsize::new(0),
                &AtomicBool::new(false),
                |r| rows.push(r),
            );
            rows
        };
        let whole = all(0..12, 2);
        assert_eq!(
            whole.iter().map(|r| r.run).collect::<Vec<_>>(),
            (0..12).collect::<Vec<_>>()
        );
        assert_eq!(whole[7].label, "seed=1 g2=0.5");
        assert_eq!(whole[7].speed, 60.0);
        let mut parts = all(0..5, 1);
        parts.extend(all(5..12, 3));
        assert_eq!(parts, whole);
        let stopped = AtomicBool::new(true);
        let mut n = 0;
        g.run_all(0..12, 2, &AtomicUsize::new(0), &stopped, |_| n += 1);
        assert_eq!(n, 0);
    }
}
