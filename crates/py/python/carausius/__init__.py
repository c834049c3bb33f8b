"""The walking stick insect of Müller-Wilm, Cruse, Dean et al. (1992), from Python.

The same model as the page and the ``carausius`` CLI, the same numbers bit for bit::

    import carausius
    run = carausius.run("fig3a", duration=20)        # a preset, a link or a scenario dict
    run["L1_x"], run.t                                # the CLI's CSV columns as NumPy arrays
    run.metrics["gait"], run.fingerprint, run.link
    table = carausius.sweep(speeds=range(10, 101, 10), seeds=range(20), duration=30)

An *experiment* is anything the CLI opens: a link (``http://…/#v2&s=60`` or its fragment
``v2&s=60``, a comparison's ``…&vs&…`` with ``side="b"``), a scenario dict (the JSON of
``carausius run --scenario``), a preset id (``carausius.presets()``), or ``None`` for the
default walk. Bad input raises ``ValueError`` with the message the CLI gives.
"""

from __future__ import annotations

import json
import math
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _core
from ._core import Experiment

__all__ = [
    "Experiment",
    "Run",
    "experiment",
    "link",
    "presets",
    "run",
    "scenario_schema",
    "sweep",
]

ExperimentLike = Union[None, str, Mapping[str, Any], Experiment]

_LEGS, _EVENT_KINDS = _core.names()
_PRESET_IDS = [p[0] for p in _core.presets()]


def experiment(
    experiment: ExperimentLike = None,
    *,
    side: str = "a",
    duration: Optional[float] = None,
    speed: Optional[float] = None,
    seed: Optional[int] = None,
) -> Experiment:
    """The experiment of a link, a scenario dict, a preset id or ``None`` (the default walk),
    with ``duration`` (s), ``speed`` (mm/s) and ``seed`` changed where given, checked whole.
    """
    if experiment is None:
        e = Experiment()
    elif isinstance(experiment, Experiment):
        e = experiment
    elif isinstance(experiment, str):
        text = experiment.strip()
        if text in _PRESET_IDS:
            e = Experiment.from_preset(text)
        else:
            e = Experiment.from_link(text, side)
    elif isinstance(experiment, Mapping):
        try:
            text = json.dumps(dict(experiment), allow_nan=False)
        except (TypeError, ValueError) as err:
            raise ValueError(f"not a scenario: {err}") from None
        e = Experiment.from_json(text)
    else:
        raise ValueError(
            "experiment must be a link, a scenario dict, a preset id "
            f"({', '.join(_PRESET_IDS)}) or None, not {type(experiment).__name__}"
        )
    return e.changed(duration=duration, speed=speed, seed=seed)


class Run:
    """One run: the trace as NumPy arrays (the CLI's CSV columns, read-only views of the
    model's own output, no copy), its step events, gait metrics, fingerprint and link."""

    def __init__(self, experiment: Experiment, out: Dict[str, Any]):
        self.experiment = experiment
        self.columns: Dict[str, np.ndarray] = {
            name: np.frombuffer(data, dtype=np.dtype(kind))
            for name, kind, data in out["columns"]
        }
        self.events: Dict[str, np.ndarray] = {
            name: np.frombuffer(data, dtype=np.dtype(kind))
            for name, kind, data in out["events"]
        }
        self.metrics: Dict[str, Any] = json.loads(out["metrics"])
        self.fingerprint: str = out["fingerprint"]

    @property
    def link(self) -> str:
        """The run's link (the fragment; the page and ``carausius run --url`` open it)."""
        return self.experiment.link()

    @property
    def t(self) -> np.ndarray:
        """Simulated time of each sample, s."""
        return self.columns["t"]

    def __getitem__(self, column: str) -> np.ndarray:
        return self.columns[column]

    def __len__(self) -> int:
        return len(self.columns["t"])

    def __repr__(self) -> str:
        return (
            f"<carausius.Run {len(self)} samples to t = {self.t[-1]:.3f} s, "
            f"{self.metrics.get('gait')} gait, fingerprint {self.fingerprint}>"
        )

    @property
    def nbytes(self) -> int:
        """Bytes the trace's arrays and the events take."""
        return sum(a.nbytes for a in self.columns.values()) + sum(
            a.nbytes for a in self.events.values()
        )

    def event_legs(self) -> np.ndarray:
        """Each event's leg name (``L1`` … ``R3``)."""
        return np.array(_LEGS)[self.events["leg"]]

    def event_kinds(self) -> np.ndarray:
        """Each event's kind (``lift_off``, ``touch_down``, …)."""
        return np.array(_EVENT_KINDS)[self.events["kind"]]

    def to_pandas(self):
        """The trace as a pandas DataFrame, one column per CSV column (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self.columns)

    def events_to_pandas(self):
        """The step events as a pandas DataFrame, leg and kind by name (needs pandas)."""
        import pandas as pd

        df = pd.DataFrame(self.events)
        df["leg"] = self.event_legs()
        df["kind"] = self.event_kinds()
        return df


def run(
    experiment: ExperimentLike = None,
    *,
    duration: Optional[float] = None,
    sample: float = _core.SAMPLE_INTERVAL,
    settle: Optional[float] = None,
    speed: Optional[float] = None,
    seed: Optional[int] = None,
    side: str = "a",
) -> Run:
    """Runs an experiment and returns its :class:`Run`.

    ``sample`` is the time between samples, s (0.001 to 1, as ``carausius run --sample``);
    ``settle`` the start of the window the metrics are measured over (default: a quarter of
    the run, at most 5 s). The interpreter is released while the model runs.
    """
    e = globals()["experiment"](
        experiment, side=side, duration=duration, speed=speed, seed=seed
    )
    return Run(e, e.run(sample=sample, settle=settle))


def link(
    experiment: ExperimentLike = None,
    *,
    base: str = "",
    duration: Optional[float] = None,
    speed: Optional[float] = None,
    seed: Optional[int] = None,
    side: str = "a",
) -> str:
    """The link of an experiment: ``base`` + ``#`` + its fragment (the fragment alone without
    ``base``), as ``carausius link --base``."""
    e = globals()["experiment"](
        experiment, side=side, duration=duration, speed=speed, seed=seed
    )
    return f"{base}#{e.link()}" if base else e.link()


def presets() -> List[Dict[str, str]]:
    """Every preset: its ``id``, ``name``, ``caption`` and ``link``."""
    return [
        {"id": i, "name": n, "caption": c, "link": l} for i, n, c, l in _core.presets()
    ]


def scenario_schema() -> Dict[str, Any]:
    """The scenario's JSON Schema: fields, defaults, ranges and units."""
    return json.loads(_core.scenario_schema())


def _numbers(values: Iterable[Any], what: str) -> List[float]:
    out = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise ValueError(f"{what} must be numbers, not {v!r:.20}")
        out.append(float(v))
    return out


def _wholes(values: Iterable[Any], what: str) -> List[int]:
    out = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
            raise ValueError(f"{what} must be whole numbers from 0, not {v!r:.20}")
        out.append(int(v))
    return out


def _texts(values: Iterable[Any], what: str) -> List[str]:
    values = [values] if isinstance(values, str) else list(values)
    if not all(isinstance(v, str) for v in values):
        raise ValueError(f"{what} must be texts")
    return values


def _grid(speeds, seeds, gains, terrains, starts) -> tuple:
    if isinstance(speeds, (int, float)):
        speeds = [speeds]
    speeds = _numbers(speeds, "speeds")
    axes: List[tuple] = []
    if gains is not None:
        if not isinstance(gains, Mapping):
            raise ValueError('gains must be a dict of rule path to gains, e.g. {"1": [0, 0.5, 1]}')
        for path, values in gains.items():
            axes.append(("gain", str(path), _numbers(values, "gains")))
    if seeds is not None:
        axes.append(("seed", _wholes(seeds, "seeds")))
    if terrains is not None:
        axes.append(("terrain", _texts(terrains, "terrains")))
    if starts is not None:
        axes.append(("start", _texts(starts, "starts")))
    return speeds, axes


def _progress_bar(total: int, progress: Any):
    """A callable taking the runs done, or None: tqdm's bar (notebook or terminal) where
    installed and wanted."""
    if progress is False or total == 0:
        return None, None
    if callable(progress):
        return progress, None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None, None
    bar = tqdm(total=total, unit="run")

    def update(done: int) -> None:
        bar.update(done - bar.n)

    return update, bar


def _table(columns: Dict[str, list]):
    """Columns as a pandas DataFrame, or a dict of NumPy arrays without pandas."""
    try:
        import pandas as pd
    except ImportError:
        return {k: np.asarray(v) for k, v in columns.items()}
    return pd.DataFrame(columns)


def sweep(
    experiment: ExperimentLike = None,
    *,
    speeds: Union[float, Sequence[float]] = tuple(range(10, 101, 10)),
    seeds: Optional[Iterable[int]] = None,
    gains: Optional[Mapping[str, Sequence[float]]] = None,
    terrains: Optional[Sequence[str]] = None,
    starts: Optional[Sequence[str]] = None,
    duration: Optional[float] = None,
    settle: float = 5.0,
    workers: Optional[int] = None,
    progress: Any = True,
    client: Any = None,
    chunk: Optional[int] = None,
    side: str = "a",
):
    """Runs a grid: the experiment at each speed (mm/s), crossed with each axis given:
    ``seeds``, ``gains`` (``{"1": [0, 0.5, 1]}``, a rule path's key to its gains),
    ``terrains`` (``["flat", "rough:1"]``), ``starts`` (``["default", "random"]``).

    Runs are numbered speed first, then gains, seeds, terrains and starts, the last fastest;
    the rows come in that order: one per run, with its link, its axes' values and the gait
    metrics of ``carausius sweep`` (measured from ``settle`` s on). A pandas DataFrame, or a
    dict of NumPy arrays without pandas.

    On one machine the runs go to ``workers`` threads (default: every core) with the
    interpreter released; ``progress`` shows a tqdm bar where tqdm is installed (False: none;
    a callable: called with the runs done). With ``client``, a ``dask.distributed.Client``,
    the grid goes to the cluster in chunks of ``chunk`` runs (see
    :mod:`carausius.distributed`); the rows are the same, in the same order.
    """
    e = globals()["experiment"](experiment, side=side, duration=duration)
    speeds, axes = _grid(speeds, seeds, gains, terrains, starts)
    if isinstance(settle, bool) or not isinstance(settle, (int, float)):
        raise ValueError("settle must be a number")
    if client is not None:
        from . import distributed

        columns = distributed.sweep_columns(
            client, e, speeds, axes, settle, chunk=chunk, progress=progress
        )
        return _table(columns)
    total = len(speeds) * math.prod(len(a[-1]) for a in axes)
    update, bar = _progress_bar(total, progress)
    try:
        columns = e.sweep(speeds, axes, settle, threads=workers, progress=update)
    finally:
        if bar is not None:
            bar.close()
    return _table(columns)
