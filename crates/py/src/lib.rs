//! `carausius._core`: the model for Python. An [`Experiment`] is a scenario (opened from a
//! link, a scenario's JSON or a preset); it runs to columns of the CLI's CSV as bytes that
//! NumPy reads in place, and sweeps grids on all cores with the interpreter released. The
//! Python package around it (`crates/py/python/carausius`) makes arrays, tables and the
//! progress bar; every check and message is the model's own, as the CLI gives them.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyTuple};

use carausius_batch::{self as batch, Axis, Grid, Value};
use carausius_sim::link::{self, Insect};
use carausius_sim::simulation::{EventKind, StepEvent};
use carausius_sim::trace::{self, Cell, Kind};
use carausius_sim::{LegId, Scenario, StartError, controls, stream};

fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// A number from Python (an int or a float, not a bool), checked against `control`.
fn number(v: &Bound<'_, PyAny>, control: &controls::Control) -> PyResult<f64> {
    let not_a_number = || value_error(format!("{} must be a number", control.label));
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(not_a_number());
    }
    let x: f64 = v.extract().map_err(|_| not_a_number())?;
    control.check(x).map_err(value_error)
}

/// The scenario of a run, from any of the forms the CLI reads.
#[pyclass(frozen, module = "carausius._core")]
#[derive(Clone)]
struct Experiment {
    scenario: Scenario,
}

#[pymethods]
impl Experiment {
    /// The default walk.
    #[new]
    fn new() -> Self {
        Experiment {
            scenario: Scenario::default(),
        }
    }

    /// The experiment of a link (a whole link or its fragment `v2&…`); `side` picks A or B of
    /// a comparison's link. A link that had to be mended to open is refused, as by the CLI's
    /// `--url`.
    #[staticmethod]
    #[pyo3(signature = (link, side = "a"))]
    fn from_link(link: &str, side: &str) -> PyResult<Self> {
        let insect: Insect = side.parse().map_err(value_error)?;
        link::open(link, insect)
            .map(|scenario| Experiment { scenario })
            .map_err(value_error)
    }

    /// The experiment of a scenario's JSON (the CLI's `--scenario` file).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        Scenario::from_json(text)
            .map(|scenario| Experiment { scenario })
            .map_err(|e| value_error(format!("not a scenario: {e}")))
    }

    /// The experiment of a preset (`fig3a`, …).
    #[staticmethod]
    fn from_preset(id: &str) -> PyResult<Self> {
        carausius_sim::presets::scenario(id)
            .map(|scenario| Experiment { scenario })
            .map_err(value_error)
    }

    /// This experiment with the changes given, checked as a whole (as the CLI checks its
    /// flags over a scenario).
    #[pyo3(signature = (duration = None, speed = None, seed = None))]
    fn changed(
        &self,
        duration: Option<&Bound<'_, PyAny>>,
        speed: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let mut s = self.scenario.clone();
        if let Some(v) = duration {
            s.duration = number(v, &controls::DURATION)?;
        }
        if let Some(v) = speed {
            s.speed = number(v, &controls::SPEED)?;
        }
        if let Some(v) = seed {
            s.seed = v
                .extract::<u64>()
                .ok()
                .filter(|_| !v.is_instance_of::<pyo3::types::PyBool>())
                .ok_or_else(|| value_error("seed must be a whole number from 0"))?;
        }
        s.validate()
            .map_err(|e| value_error(format!("invalid scenario: {e}")))?;
        Ok(Experiment { scenario: s })
    }

    /// The experiment's link (the fragment, without `#`).
    fn link(&self) -> String {
        link::encode(&self.scenario)
    }

    /// The experiment as the JSON the CLI's `--scenario` reads.
    fn json(&self) -> String {
        serde_json::to_string(&self.scenario).unwrap_or_default()
    }

    /// Simulated time, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.scenario.duration
    }

    /// The default start of the metrics' window, s.
    #[getter]
    fn default_settle(&self) -> f64 {
        stream::default_settle(&self.scenario)
    }

    /// An experiment goes to another process (a Dask worker) as its link, which carries it
    /// exactly.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        Ok((
            py.get_type::<Experiment>().getattr("from_link")?,
            (self.link(),),
        ))
    }

    fn __repr__(&self) -> String {
        format!("Experiment('{}')", self.link())
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.scenario == other.scenario
    }

    /// Runs the experiment. Returns a dict: `columns` (name, type, bytes) in the CSV's order,
    /// `events` the same for the step events, `metrics` (JSON), `fingerprint` (16 hex digits)
    /// and `samples`.
    #[pyo3(signature = (sample = None, settle = None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        sample: Option<&Bound<'py, PyAny>>,
        settle: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let sample = match sample {
            Some(v) => number(v, &controls::SAMPLE_INTERVAL)?,
            None => controls::SAMPLE_INTERVAL.default,
        };
        let settle = match settle {
            Some(v) => number(
                v,
                &controls::Control {
                    label: "settle",
                    ..controls::DURATION
                },
            )?,
            None => stream::default_settle(&self.scenario),
        };
        let s = &self.scenario;
        let (columns, events, outcome) = py
            .detach(|| run_columns(s, sample, settle))
            .map_err(|e| value_error(format!("invalid scenario: {e}")))?;
        let out = PyDict::new(py);
        let n = columns.rows;
        out.set_item("samples", n)?;
        out.set_item("columns", columns.into_python(py)?)?;
        out.set_item("events", events.into_python(py)?)?;
        out.set_item(
            "metrics",
            serde_json::to_string(&outcome.metrics).unwrap_or_default(),
        )?;
        out.set_item(
            "fingerprint",
            outcome.fingerprint.map(|f| format!("{f:016x}")),
        )?;
        Ok(out)
    }

    /// Runs the runs `start..stop` of a grid over this experiment on `threads` threads (all
    /// cores if none), with the interpreter released, calling `progress(done)` now and then.
    /// `speeds` in mm/s; `axes` a list of `("gain", path, values)`, `("seed", values)`,
    /// `("terrain", texts)`, `("start", texts)`. Returns a dict of columns (lists).
    #[pyo3(signature = (speeds, axes, settle, start = 0, stop = None, threads = None, progress = None))]
    #[allow(clippy::too_many_arguments)]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        speeds: Vec<f64>,
        axes: &Bound<'py, PyList>,
        settle: &Bound<'py, PyAny>,
        start: usize,
        stop: Option<usize>,
        threads: Option<usize>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        batch::check_speeds(&speeds).map_err(value_error)?;
        let axes = axes
            .iter()
            .map(|a| axis(&a))
            .collect::<PyResult<Vec<Axis>>>()?;
        let settle = number(
            settle,
            &controls::Control {
                label: "settle",
                ..controls::DURATION
            },
        )?;
        let grid = Grid {
            base: self.scenario.clone(),
            speeds,
            axes,
            settle,
        };
        let runs = start.min(grid.len())..stop.unwrap_or(grid.len()).min(grid.len());
        let threads = batch::threads(threads, runs.len());
        let (done, halt) = (AtomicUsize::new(0), AtomicBool::new(false));
        let mut rows = Vec::with_capacity(runs.len());
        let mut interrupted: Option<PyErr> = None;
        let every = Duration::from_millis(100);
        py.detach(|| {
            let mut last = Instant::now();
            grid.run_all(runs.clone(), threads, &done, &halt, |row| {
                rows.push(row);
                if last.elapsed() >= every || rows.len() == runs.len() {
                    last = Instant::now();
                    Python::attach(|py| {
                        let report = match &progress {
                            Some(p) => p.call1(py, (rows.len(),)).map(|_| ()),
                            None => Ok(()),
                        };
                        if let Err(e) = report.and_then(|()| py.check_signals()) {
                            halt.store(true, Ordering::Relaxed);
                            interrupted.get_or_insert(e);
                        }
                    });
                }
            });
        });
        if let Some(e) = interrupted {
            return Err(e);
        }
        rows_to_python(py, &grid, &rows)
    }
}

/// One axis from its Python form.
fn axis(a: &Bound<'_, PyAny>) -> PyResult<Axis> {
    let t = a
        .cast::<PyTuple>()
        .map_err(|_| value_error("an axis must be a tuple"))?;
    let kind: String = t.get_item(0)?.extract()?;
    let list = |i: usize| t.get_item(i);
    match kind.as_str() {
        "gain" => {
            let path: String = list(1)?.extract()?;
            let values: Vec<f64> = list(2)?
                .extract()
                .map_err(|_| value_error("gains must be numbers"))?;
            Axis::gain(&path, values).map_err(value_error)
        }
        "seed" => {
            let values: Vec<u64> = list(1)?
                .extract()
                .map_err(|_| value_error("seeds must be whole numbers from 0"))?;
            Axis::seeds(values).map_err(value_error)
        }
        "terrain" => {
            let texts: Vec<String> = list(1)?
                .extract()
                .map_err(|_| value_error("terrains must be texts (flat, rough:1, …)"))?;
            Axis::terrains(&texts).map_err(value_error)
        }
        "start" => {
            let texts: Vec<String> = list(1)?
                .extract()
                .map_err(|_| value_error("starts must be texts (default, random, …)"))?;
            Axis::starts(&texts).map_err(value_error)
        }
        other => Err(value_error(format!(
            "no axis {other:.20} (gain, seed, terrain or start)"
        ))),
    }
}

/// A grid's rows as columns: `run`, `link`, `speed`, each axis's, each measure, `error`.
fn rows_to_python<'py>(
    py: Python<'py>,
    grid: &Grid,
    rows: &[batch::Row],
) -> PyResult<Bound<'py, PyDict>> {
    let value = |v: &Value| -> PyResult<Bound<'py, PyAny>> {
        Ok(match v {
            Value::Number(x) => x.into_pyobject(py)?.into_any(),
            Value::Whole(x) => x.into_pyobject(py)?.into_any(),
            Value::Text(t) => t.into_pyobject(py)?.into_any(),
        })
    };
    let out = PyDict::new(py);
    out.set_item("run", rows.iter().map(|r| r.run).collect::<Vec<_>>())?;
    out.set_item(
        "link",
        rows.iter().map(|r| r.link.as_str()).collect::<Vec<_>>(),
    )?;
    out.set_item("speed", rows.iter().map(|r| r.speed).collect::<Vec<_>>())?;
    for (k, a) in grid.axes.iter().enumerate() {
        let col = rows
            .iter()
            .map(|r| value(&a.value(r.values[k])))
            .collect::<PyResult<Vec<_>>>()?;
        out.set_item(a.name(), PyList::new(py, col)?)?;
    }
    let names = batch::measure_names();
    let mut cols: Vec<Vec<Bound<'py, PyAny>>> = vec![Vec::with_capacity(rows.len()); names.len()];
    for r in rows {
        match &r.metrics {
            Ok(m) => {
                for (c, v) in cols.iter_mut().zip(batch::measures(m)) {
                    c.push(value(&v)?);
                }
            }
            Err(_) => {
                for c in &mut cols {
                    c.push(py.None().into_bound(py));
                }
            }
        }
    }
    for (name, c) in names.iter().zip(cols) {
        out.set_item(name, PyList::new(py, c)?)?;
    }
    out.set_item(
        "error",
        rows.iter()
            .map(|r| r.metrics.as_ref().err().cloned())
            .collect::<Vec<_>>(),
    )?;
    Ok(out)
}

/// A column of numbers being filled, in its own type.
enum Column {
    F64(Vec<f64>),
    F32(Vec<f32>),
    I8(Vec<i8>),
    Bool(Vec<bool>),
}

impl Column {
    fn new(kind: Kind, n: usize) -> Column {
        match kind {
            Kind::F64 => Column::F64(Vec::with_capacity(n)),
            Kind::F32 => Column::F32(Vec::with_capacity(n)),
            Kind::I8 => Column::I8(Vec::with_capacity(n)),
            Kind::Bool => Column::Bool(Vec::with_capacity(n)),
        }
    }

    fn push(&mut self, c: Cell) {
        match (self, c) {
            (Column::F64(v), Cell::F64(x)) => v.push(x),
            (Column::F32(v), Cell::F32(x)) => v.push(x),
            (Column::I8(v), Cell::I8(x)) => v.push(x),
            (Column::Bool(v), Cell::Bool(x)) => v.push(x),
            _ => unreachable!("a cell of another type than its column"),
        }
    }

    /// The NumPy type and the bytes (native order) of the column, which is dropped.
    fn into_bytes<'py>(self, py: Python<'py>) -> PyResult<(&'static str, Bound<'py, PyBytes>)> {
        fn fill<'py, const N: usize, T: Copy>(
            py: Python<'py>,
            v: &[T],
            bytes: impl Fn(T) -> [u8; N],
        ) -> PyResult<Bound<'py, PyBytes>> {
            PyBytes::new_with(py, v.len() * N, |buf| {
                for (b, x) in buf.chunks_exact_mut(N).zip(v) {
                    b.copy_from_slice(&bytes(*x));
                }
                Ok(())
            })
        }
        Ok(match self {
            Column::F64(v) => ("f8", fill(py, &v, f64::to_ne_bytes)?),
            Column::F32(v) => ("f4", fill(py, &v, f32::to_ne_bytes)?),
            Column::I8(v) => ("i1", fill(py, &v, i8::to_ne_bytes)?),
            Column::Bool(v) => ("?", fill(py, &v, |b: bool| [b as u8])?),
        })
    }
}

/// Named columns filled row by row.
struct Table {
    names: Vec<String>,
    columns: Vec<Column>,
    rows: usize,
}

impl Table {
    fn new(spec: Vec<(String, Kind)>, n: usize) -> Table {
        let (names, columns) = spec
            .into_iter()
            .map(|(name, kind)| (name, Column::new(kind, n)))
            .unzip();
        Table {
            names,
            columns,
            rows: 0,
        }
    }

    /// A list of `(name, type, bytes)`, each column turned into bytes and dropped in turn, so
    /// that the table is never held twice.
    fn into_python<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for (name, c) in self.names.into_iter().zip(self.columns) {
            let (kind, bytes) = c.into_bytes(py)?;
            list.append((name, kind, bytes))?;
        }
        Ok(list)
    }
}

/// The step events' columns.
fn event_columns() -> Vec<(String, Kind)> {
    let mut c: Vec<(String, Kind)> = vec![
        ("t".into(), Kind::F64),
        ("leg".into(), Kind::I8),
        ("kind".into(), Kind::I8),
    ];
    for n in ["x", "y", "z", "wx", "wy", "wz", "threshold", "vx", "speed"] {
        c.push((n.into(), Kind::F64));
    }
    for key in carausius_sim::coordination::PathId::ALL.map(|p| p.key()) {
        c.push((format!("shift{key}"), Kind::F64));
    }
    c
}

fn event_cells(e: &StepEvent, mut f: impl FnMut(Cell)) {
    f(Cell::F64(e.t));
    f(Cell::I8(e.leg.index() as i8));
    let kind = EventKind::ALL
        .iter()
        .position(|k| *k == e.kind)
        .unwrap_or(0);
    f(Cell::I8(kind as i8));
    for v in e.pos.to_array().into_iter().chain(e.world.to_array()) {
        f(Cell::F64(v));
    }
    for v in [e.threshold, e.vx, e.speed].into_iter().chain(e.shifts) {
        f(Cell::F64(v));
    }
}

/// Runs `s` into the trace's columns and the events' columns, in exactly the memory they need.
fn run_columns(
    s: &Scenario,
    sample: f64,
    settle: f64,
) -> Result<(Table, Table, stream::Outcome), StartError> {
    let n = stream::sample_count(s, sample) as usize;
    let mut samples = Table::new(trace::columns(), n);
    let mut events = Table::new(event_columns(), 0);
    let options = stream::Options {
        sample,
        settle,
        samples: true,
        fingerprint: true,
    };
    let outcome = stream::run::<StartError>(
        s,
        &options,
        |x| {
            let mut k = 0;
            trace::cells(x, |c| {
                samples.columns[k].push(c);
                k += 1;
            });
            samples.rows += 1;
            Ok(())
        },
        |evs| {
            for e in evs {
                let mut k = 0;
                event_cells(e, |c| {
                    events.columns[k].push(c);
                    k += 1;
                });
                events.rows += 1;
            }
            Ok(())
        },
    )?;
    Ok((samples, events, outcome))
}

/// Every preset: `(id, name, caption, link)`.
#[pyfunction]
fn presets() -> Vec<(&'static str, &'static str, &'static str, String)> {
    carausius_sim::presets::PRESETS
        .iter()
        .map(|p| (p.id, p.name, p.caption, link::encode(&(p.scenario)())))
        .collect()
}

/// The scenario's JSON Schema, as JSON text.
#[pyfunction]
fn scenario_schema() -> String {
    carausius_sim::scenario::json_schema().to_string()
}

/// Names of the legs (an event's `leg` indexes it) and of the event kinds (`kind`).
#[pyfunction]
fn names() -> (Vec<&'static str>, Vec<&'static str>) {
    (
        LegId::ALL.iter().map(|l| l.name()).collect(),
        EventKind::ALL.iter().map(|k| k.name()).collect(),
    )
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Experiment>()?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_schema, m)?)?;
    m.add_function(wrap_pyfunction!(names, m)?)?;
    m.add("SAMPLE_INTERVAL", controls::SAMPLE_INTERVAL.default)?;
    Ok(())
}
