//! `carausius sweep`: a grid of runs over walking speed (and optionally one rule gain, the
//! seed, or the terrain), in parallel over all cores, streamed to CSV row by row, with a
//! figure in the style of Graham (1972).

use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize};

use carausius_batch::{self as batch, Axis, Grid};
use carausius_plot::{Figure, SweepPoint};
use carausius_sim::GaitMetrics;
use indicatif::{ProgressBar, ProgressStyle};

use crate::Failure;
use crate::args::{self, ScenarioArgs};

fn vary(text: &str) -> Result<Axis, String> {
    text.parse()
}

/// The speeds of a sweep, mm/s.
#[derive(Clone, Debug)]
pub struct Speeds(pub Vec<f64>);

impl Default for Speeds {
    fn default() -> Self {
        Speeds(carausius_sim::sweep::speeds(carausius_sim::sweep::SPEEDS))
    }
}

/// As `--speeds` reads them: FROM:TO:COUNT.
impl std::fmt::Display for Speeds {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = &self.0;
        let (first, last) = (v.first().unwrap_or(&0.0), v.last().unwrap_or(&0.0));
        write!(f, "{first}:{last}:{}", v.len())
    }
}

fn speeds(text: &str) -> Result<Speeds, String> {
    batch::speeds(text).map(Speeds)
}

#[derive(clap::Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Walking speeds: FROM:TO:COUNT, mm/s (COUNT evenly spaced values).
    #[arg(long, value_name = "FROM:TO:COUNT", default_value_t = Speeds::default(), value_parser = speeds)]
    pub speeds: Speeds,
    /// A further axis, crossed with the speeds and any other: gain:PATH:FROM:TO:COUNT (PATH a
    /// rule path's key), seed:FIRST:COUNT, terrain:T1,T2,… (as --terrain, e.g.
    /// terrain:flat,rough:1,rough:2) or start:P1,P2,… (default, random, contralateral-equal).
    /// Repeatable: runs are numbered speed first, the last axis fastest.
    #[arg(long, value_name = "AXIS", value_parser = vary)]
    pub vary: Vec<Axis>,
    /// Start of the window the metrics are measured over, s.
    #[arg(long, value_name = "S", default_value_t = carausius_sim::sweep::SETTLE, value_parser = args::non_negative_seconds)]
    pub settle: f64,
    /// Write one CSV row per run here ("-" for standard output).
    #[arg(long, value_name = "PATH", default_value = "sweep.csv")]
    pub out: PathBuf,
    /// Write the figure (stance and swing duration, and TCS, against speed) here.
    #[arg(long, value_name = "PATH")]
    pub svg: Option<PathBuf>,
    /// Write the gait table against speed (Markdown: swing, stance, phases, most legs in
    /// swing, TCS, worst margin, time unsupported, steps to recovery; over the second axis:
    /// means, the most and the worst) here.
    #[arg(long, value_name = "PATH")]
    pub table: Option<PathBuf>,
    /// Write the robustness map here (SVG): one cell per run, speed across, the second axis
    /// down, coloured by the worst stability margin; a cross where ipsilateral neighbours
    /// swung together.
    #[arg(long, value_name = "PATH")]
    pub map: Option<PathBuf>,
    /// Threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
}

pub fn run(a: SweepArgs) -> Result<(), Failure> {
    let base = a.scenario.build()?;
    let duration = base.duration;
    let grid = Grid {
        base,
        speeds: a.speeds.0.clone(),
        axes: a.vary.clone(),
        settle: a.settle,
    };
    let total = grid.len();
    let per_speed = grid.per_speed();
    let mut out: Box<dyn Write> = if a.out.as_os_str() == "-" {
        Box::new(std::io::stdout().lock())
    } else {
        Box::new(std::io::BufWriter::new(
            std::fs::File::create(&a.out)
                .map_err(|e| Failure::Io(format!("cannot write {}: {e}", a.out.display())))?,
        ))
    };
    let io = |e: std::io::Error| Failure::Io(format!("cannot write {}: {e}", a.out.display()));
    out.write_all(batch::csv_header().as_bytes()).map_err(io)?;

    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {elapsed} elapsed, {eta} to go")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    // The figures need every run's measures; without them only the rows are kept, while they
    // wait their turn, so memory does not grow with the length of the sweep.
    let (keep_points, keep_cells) = (a.svg.is_some(), a.table.is_some() || a.map.is_some());
    let mut points = Vec::with_capacity(if keep_points { total } else { 0 });
    let mut cells: Vec<Cell> = Vec::with_capacity(if keep_cells { total } else { 0 });
    let mut write_error = None;
    let (done, stop) = (AtomicUsize::new(0), AtomicBool::new(false));
    grid.run_all(
        0..total,
        batch::threads(a.jobs, total),
        &done,
        &stop,
        |row| {
            bar.inc(1);
            if write_error.is_none() {
                write_error = out.write_all(batch::csv_row(&row).as_bytes()).err();
            }
            if let Ok(m) = &row.metrics {
                if keep_cells {
                    cells.push(Cell {
                        speed_index: row.run / per_speed,
                        row: row.run % per_speed,
                        label: row.label.clone(),
                        metrics: m.clone(),
                    });
                }
                if keep_points {
                    points.push(SweepPoint {
                        speed: row.speed,
                        group: row.label.clone(),
                        swing: m.swing_duration,
                        stance: m.stance_duration,
                        tcs: m.tcs,
                    });
                }
            }
        },
    );
    bar.finish_and_clear();
    if let Some(e) = write_error {
        return Err(io(e));
    }
    out.flush().map_err(io)?;
    if let Some(path) = &a.svg {
        let svg = carausius_plot::sweep(
            &points,
            &Figure::new(900.0, 360.0, "Speed sweep (after Graham 1972)"),
        );
        std::fs::write(path, svg)
            .map_err(|e| Failure::Io(format!("cannot write {}: {e}", path.display())))?;
    }
    let write = |path: &PathBuf, text: String| {
        std::fs::write(path, text)
            .map_err(|e| Failure::Io(format!("cannot write {}: {e}", path.display())))
    };
    if let Some(path) = &a.table {
        write(path, gait_table(&a.speeds.0, &cells))?;
    }
    if let Some(path) = &a.map {
        write(path, robustness_map(&a.speeds.0, per_speed, &cells))?;
    }
    eprintln!("{total} runs of {duration} s");
    Ok(())
}

/// One finished run's place in the grid and its measures.
struct Cell {
    speed_index: usize,
    row: usize,
    label: String,
    metrics: GaitMetrics,
}

/// The gait table against speed, Markdown (see `--table`).
fn gait_table(speeds: &[f64], cells: &[Cell]) -> String {
    use carausius_sim::LegId;
    use carausius_sim::metrics::circular_mean;
    let mut t = String::from(
        "| speed mm/s | runs | gait | swing s | stance s | phase L1 L2 L3 R1 R2 R3 | most legs in swing | TCS | worst margin mm | time unsupported s | steps to recovery |\n",
    );
    t.push_str("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (k, v) in speeds.iter().enumerate() {
        let runs: Vec<&GaitMetrics> = cells
            .iter()
            .filter(|c| c.speed_index == k)
            .map(|c| &c.metrics)
            .collect();
        if runs.is_empty() {
            continue;
        }
        let n = runs.len() as f64;
        let mean = |f: &dyn Fn(&GaitMetrics) -> f64| runs.iter().map(|m| f(m)).sum::<f64>() / n;
        let mut gaits: Vec<&str> = runs.iter().map(|m| m.gait.as_str()).collect();
        gaits.sort();
        gaits.dedup();
        let phases: Vec<String> = LegId::ALL
            .iter()
            .map(|l| {
                let p = circular_mean(runs.iter().map(|m| m.legs[l.index()].phase));
                format!("{:.2}", p.unwrap_or(0.0))
            })
            .collect();
        let recovery = runs
            .iter()
            .map(|m| m.steps_to_recovery)
            .try_fold(0, |a, r| r.map(|r| a.max(r)))
            .map_or("never".to_string(), |r| r.to_string());
        t.push_str(&format!(
            "| {v} | {} | {} | {:.3} | {:.3} | {} | {} | {:.2} | {:.2} | {:.3} | {} |\n",
            runs.len(),
            gaits.join(", "),
            mean(&|m| m.swing_duration),
            mean(&|m| m.stance_duration),
            phases.join(" "),
            runs.iter().map(|m| m.max_legs_in_swing).max().unwrap_or(0),
            mean(&|m| m.tcs),
            runs.iter()
                .map(|m| m.min_stability_margin)
                .fold(f64::INFINITY, f64::min),
            runs.iter().map(|m| m.time_unsupported).sum::<f64>(),
            recovery
        ));
    }
    t
}

/// The robustness map, SVG (see `--map`): worst margin from red (unsupported) through white
/// (0) to green (4 mm or more).
fn robustness_map(speeds: &[f64], rows: usize, cells: &[Cell]) -> String {
    let (cw, ch, left, top) = (36.0, 14.0, 90.0, 40.0);
    let width = left + cw * speeds.len() as f64 + 20.0;
    let height = top + ch * rows as f64 + 50.0;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{left}\" y=\"16\" font-size=\"13\">Worst stability margin per run (red: support lost; ×: ipsilateral neighbours swung together)</text>\n"
    );
    for c in cells {
        let m = &c.metrics;
        let x = left + cw * c.speed_index as f64;
        let y = top + ch * c.row as f64;
        let g = m.min_stability_margin;
        let colour = if g < 0.0 || g.is_nan() {
            "rgb(215,48,39)".to_string()
        } else {
            let f = (g / 4.0).clamp(0.0, 1.0);
            let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
            format!(
                "rgb({},{},{})",
                mix(255.0, 26.0),
                mix(255.0, 152.0),
                mix(255.0, 80.0)
            )
        };
        s.push_str(&format!(
            "<rect x=\"{x}\" y=\"{y}\" width=\"{cw}\" height=\"{ch}\" fill=\"{colour}\" stroke=\"#ccc\"><title>{} mm/s {}: margin {:.2} mm, unsupported {:.3} s, {} overlaps</title></rect>\n",
            speeds[c.speed_index], c.label, g, m.time_unsupported, m.ipsilateral_overlaps
        ));
        if m.ipsilateral_overlaps > 0 {
            s.push_str(&format!(
                "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">×</text>\n",
                x + cw / 2.0,
                y + ch - 3.0
            ));
        }
        if c.speed_index == 0 {
            s.push_str(&format!(
                "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>\n",
                left - 4.0,
                y + ch - 3.0,
                c.label
            ));
        }
    }
    for (k, v) in speeds.iter().enumerate() {
        s.push_str(&format!(
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{v}</text>\n",
            left + cw * (k as f64 + 0.5),
            top + ch * rows as f64 + 14.0
        ));
    }
    s.push_str(&format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">walking speed, mm/s</text>\n</svg>\n",
        left + cw * speeds.len() as f64 / 2.0,
        top + ch * rows as f64 + 34.0
    ));
    s
}
