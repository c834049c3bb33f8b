//! `carausius`: the stick-insect walking model from the command line.
//!
//! ```text
//! carausius run [--scenario FILE.json] [--speed MM_PER_S] [--duration S] [--seed N]
//!               [--start default|random|contralateral-equal]
//!               [--hold LEG:START_S:DURATION_S]...
//!               [--terrain flat|obstacle:X0:LENGTH:HEIGHT|hole:X0:LENGTH:DEPTH|rough:AMPLITUDE]
//!               [--rules 1,2,3,4|none] [--at T:KEY=VALUE]... [--url LINK]
//!               [--csv PATH] [--sample S] [--svg-dir DIR] [--summary] [--fingerprint]
//! ```
//! Flags override the scenario file. Bad input gives a one-line error naming the flag and what
//! is allowed, and exit status 2.

mod args;
mod sweep;

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use carausius_plot::{Figure, PathFrame};
use carausius_sim::simulation::StepEvent;
use carausius_sim::trace::{self, Sample};
use carausius_sim::{LegId, Scenario, StartError, Trace, stream};

use args::{ScenarioArgs, UsageError};

#[derive(Parser)]
#[command(
    name = "carausius",
    version,
    about = "The walking stick insect of Müller-Wilm, Cruse, Dean et al. (1992), from the command line"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scenario: CSV trace, SVG figures, gait metrics, run fingerprint.
    Run(RunArgs),
    /// Print the link of a scenario (the page opens it; `run --url` runs it).
    Link(LinkArgs),
    /// Run a grid over walking speed (crossed with any further axes), in parallel; CSV and a figure.
    Sweep(sweep::SweepArgs),
    /// Print, as JSON, the run fingerprints of every preset and of N seeded random scenarios
    /// (to compare runs across platforms).
    Fingerprints(FingerprintsArgs),
    /// Time the model's step natively and print, as JSON, nanoseconds per step: the walk and
    /// rounds of `carausius_sim::bench`, as the page's `carausius_bench_step` times them.
    BenchStep,
}

#[derive(clap::Args)]
struct LinkArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Put this address before the fragment (e.g. http://127.0.0.1:8080/).
    #[arg(long, value_name = "URL", default_value = "")]
    base: String,
}

#[derive(clap::Args)]
struct FingerprintsArgs {
    /// How many random scenarios (seeds 0 … N−1).
    #[arg(long, value_name = "N", default_value_t = 8)]
    random: u64,
}

#[derive(clap::Args)]
struct RunArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Write the trace as CSV to PATH ("-" for standard output).
    #[arg(long, value_name = "PATH")]
    csv: Option<PathBuf>,
    /// Time between trace samples, s (0.001 to 1).
    #[arg(long, value_name = "S", default_value_t = 0.01, value_parser = args::sample_interval, allow_negative_numbers = true)]
    sample: f64,
    /// Write the figures (step pattern, podogram, tarsus paths, joint angles) as SVG into DIR
    /// (the only output that keeps the whole run in memory).
    #[arg(long, value_name = "DIR")]
    svg_dir: Option<PathBuf>,
    /// Print the gait metrics as JSON.
    #[arg(long)]
    summary: bool,
    /// Print the run fingerprint: the digest of the run over its first 10 s, or up to 10 s
    /// after its last intervention (the page shows the same).
    #[arg(long)]
    fingerprint: bool,
    /// Start of the window the metrics are measured over, s (default: a quarter of the run,
    /// at most 5 s), so that the start does not count.
    #[arg(long, value_name = "S", value_parser = args::non_negative_seconds, allow_negative_numbers = true)]
    settle: Option<f64>,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind::*;
            if matches!(e.kind(), DisplayHelp | DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            return usage_error(&UsageError::from_clap(&e));
        }
    };
    let result = match cli.command {
        Command::Run(run_args) => run(run_args),
        Command::Link(a) => a.scenario.build().map_err(Failure::from).map(|s| {
            println!("{}#{}", a.base, carausius_sim::link::encode(&s));
        }),
        Command::Fingerprints(a) => fingerprints(a.random),
        Command::Sweep(a) => sweep::run(a),
        Command::BenchStep => bench_step(),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(e)) => usage_error(&e),
        Err(Failure::Io(message)) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn usage_error(e: &UsageError) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(2)
}

pub(crate) enum Failure {
    Usage(UsageError),
    Io(String),
}

impl From<StartError> for Failure {
    fn from(e: StartError) -> Self {
        Failure::Usage(UsageError::scenario(&e))
    }
}

impl From<UsageError> for Failure {
    fn from(e: UsageError) -> Self {
        Failure::Usage(e)
    }
}

fn write(path: &Path, contents: &str) -> Result<(), Failure> {
    if path == Path::new("-") {
        print!("{contents}");
        return Ok(());
    }
    std::fs::write(path, contents)
        .map_err(|e| Failure::Io(format!("cannot write {}: {e}", path.display())))
}

/// Run fingerprint of `s`, as 16 hex digits.
fn fingerprint(s: &Scenario) -> Result<String, Failure> {
    let f = Trace::fingerprint(s).map_err(|e| UsageError::scenario(&e))?;
    Ok(format!("{f:016x}"))
}

fn fingerprints(random: u64) -> Result<(), Failure> {
    let mut out = serde_json::Map::new();
    for p in carausius_sim::presets::PRESETS {
        out.insert(p.id.to_string(), fingerprint(&(p.scenario)())?.into());
    }
    for seed in 0..random {
        let s = carausius_sim::presets::random(seed);
        out.insert(format!("random-{seed}"), fingerprint(&s)?.into());
    }
    println!("{}", serde_json::Value::Object(out));
    Ok(())
}

fn bench_step() -> Result<(), Failure> {
    let start = std::time::Instant::now();
    let times = carausius_sim::bench::time_steps(|| start.elapsed().as_secs_f64() * 1e3)
        .ok_or_else(|| Failure::Io("the bench walk did not start".into()))?;
    let json = serde_json::to_string(&times).map_err(|e| Failure::Io(e.to_string()))?;
    println!("{json}");
    Ok(())
}

fn run(a: RunArgs) -> Result<(), Failure> {
    let scenario = a.scenario.build()?;
    if a.fingerprint && a.csv.is_none() && a.svg_dir.is_none() && !a.summary {
        println!("{}", fingerprint(&scenario)?);
        return Ok(());
    }
    let settle = a
        .settle
        .unwrap_or(stream::default_settle(&scenario))
        .min(scenario.duration);
    // The one-line report on standard error (unless the CSV goes to standard output).
    let report = !a.summary && a.csv.as_deref() != Some(Path::new("-"));
    let mut csv = a.csv.as_deref().map(CsvOut::create).transpose()?;
    // The run is streamed: each sample goes to the CSV as it is taken, and is kept only for
    // the figures.
    let mut kept = a.svg_dir.as_ref().map(|_| Vec::new());
    let mut kept_events: Option<Vec<StepEvent>> = a.svg_dir.as_ref().map(|_| Vec::new());
    let options = stream::Options {
        sample: a.sample,
        settle,
        samples: csv.is_some() || kept.is_some(),
        fingerprint: a.fingerprint || report,
    };
    let outcome = stream::run(
        &scenario,
        &options,
        |sample| {
            if let Some(csv) = &mut csv {
                csv.row(sample)?;
            }
            if let Some(kept) = &mut kept {
                kept.push(*sample);
            }
            Ok::<(), Failure>(())
        },
        |events| {
            if let Some(kept) = &mut kept_events {
                kept.extend(events.cloned());
            }
            Ok(())
        },
    )?;
    if let Some(csv) = csv {
        csv.finish()?;
    }
    let metrics = outcome.metrics;
    let fingerprint = outcome.fingerprint.map(|f| format!("{f:016x}"));
    if a.fingerprint
        && let Some(f) = &fingerprint
    {
        println!("{f}");
    }
    if let (Some(dir), Some(samples), Some(events)) = (&a.svg_dir, &kept, &kept_events) {
        write_figures(dir, &scenario, samples, events)?;
    }
    if a.summary {
        let json = serde_json::to_string_pretty(&metrics).expect("metrics serialise");
        println!("{json}");
    }
    if report && let Some(fingerprint) = fingerprint {
        eprintln!(
            "{:.1} s at {} mm/s: {} gait, TCS {:.2}, swing {:.3} s, stance {:.3} s, fingerprint {}",
            scenario.duration,
            scenario.speed,
            metrics.gait,
            metrics.tcs,
            metrics.swing_duration,
            metrics.stance_duration,
            fingerprint
        );
    }
    Ok(())
}

/// The trace's CSV, written row by row as the run goes (the text form of [`Trace::to_csv`]).
struct CsvOut {
    path: PathBuf,
    out: BufWriter<Box<dyn Write>>,
    row: String,
}

impl CsvOut {
    fn create(path: &Path) -> Result<CsvOut, Failure> {
        let sink: Box<dyn Write> = if path == Path::new("-") {
            Box::new(std::io::stdout().lock())
        } else {
            Box::new(
                File::create(path)
                    .map_err(|e| Failure::Io(format!("cannot write {}: {e}", path.display())))?,
            )
        };
        let mut csv = CsvOut {
            path: path.to_path_buf(),
            out: BufWriter::with_capacity(1 << 16, sink),
            row: String::new(),
        };
        trace::csv_header(&mut csv.row);
        csv.flush_row()?;
        Ok(csv)
    }

    fn row(&mut self, s: &Sample) -> Result<(), Failure> {
        trace::csv_row(&mut self.row, s);
        self.flush_row()
    }

    fn flush_row(&mut self) -> Result<(), Failure> {
        let r = self.out.write_all(self.row.as_bytes());
        self.row.clear();
        r.map_err(|e| self.failure(e))
    }

    fn finish(mut self) -> Result<(), Failure> {
        self.out.flush().map_err(|e| self.failure(e))
    }

    fn failure(&self, e: std::io::Error) -> Failure {
        Failure::Io(format!("cannot write {}: {e}", self.path.display()))
    }
}

fn write_figures(
    dir: &Path,
    scenario: &Scenario,
    s: &[Sample],
    events: &[StepEvent],
) -> Result<(), Failure> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::Io(format!("cannot create {}: {e}", dir.display())))?;
    let mut caption = format!(
        "{} mm/s, {} terrain",
        scenario.speed,
        scenario.terrain.name()
    );
    if scenario.turn != 0.0 {
        caption += &format!(", {}", carausius_sim::controls::turn_text(scenario.turn));
    }
    if !scenario.without.is_empty() {
        caption += &format!(", {}", scenario.without.label());
    }
    let figures = [
        (
            "step_pattern.svg",
            carausius_plot::step_pattern(
                s,
                events,
                &scenario.step,
                &Figure::new(900.0, 420.0, format!("Step pattern: {caption}")),
            ),
        ),
        (
            "podogram.svg",
            carausius_plot::podogram(
                s,
                &Figure::new(900.0, 260.0, format!("Podogram: {caption}")),
            ),
        ),
        (
            "tarsus_path_R1.svg",
            carausius_plot::tarsus_path(
                s,
                events,
                LegId::R1,
                PathFrame::Body,
                &scenario.terrain,
                &Figure::new(520.0, 320.0, "R1 tarsus, side view, body frame"),
            ),
        ),
        (
            "tarsus_world_R1.svg",
            carausius_plot::tarsus_path(
                s,
                events,
                LegId::R1,
                PathFrame::World,
                &scenario.terrain,
                &Figure::new(900.0, 320.0, "R1 tarsus over the ground"),
            ),
        ),
        (
            "stability_margin.svg",
            carausius_plot::stability_margin(
                s,
                &Figure::new(900.0, 260.0, format!("Stability margin: {caption}")),
            ),
        ),
        (
            "joint_angles_L3.svg",
            carausius_plot::joint_angles(
                s,
                LegId::L3,
                &Figure::new(900.0, 320.0, "L3 joint angles"),
            ),
        ),
    ];
    for (name, svg) in figures {
        write(&dir.join(name), &svg)?;
    }
    Ok(())
}
