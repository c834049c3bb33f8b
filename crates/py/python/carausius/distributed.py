"""Sweeps across machines, on Dask.

``carausius.sweep(..., client=client)`` cuts the grid into chunks of consecutive runs, sends
each chunk to the cluster as the experiment's link (which carries it exactly) and the grid's
axes, and gathers the rows in the grid's order. Run ``i`` of a grid is the same run wherever
it is made, so the table equals the local sweep's, row for row.

Every worker needs this package, the same version (``pip install`` it where the workers run).
A real cluster::

    # on the scheduler's machine:   dask scheduler
    # on each worker machine:       dask worker tcp://SCHEDULER:8786 --nthreads 1 --nworkers auto
    from dask.distributed import Client
    table = carausius.sweep(speeds=..., seeds=range(1000), client=Client("tcp://SCHEDULER:8786"))

Each task runs its chunk on one thread, so a worker with ``--nthreads N`` runs N chunks at
once.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional

from ._core import Experiment


def _chunk(link: str, speeds: List[float], axes: List[tuple], settle: float, start: int, stop: int):
    """Runs ``start..stop`` of the grid on one thread (a Dask task)."""
    e = Experiment.from_link(link)
    return e.sweep(speeds, axes, settle, start=start, stop=stop, threads=1, progress=None)


def sweep_columns(
    client: Any,
    experiment: Experiment,
    speeds: List[float],
    axes: List[tuple],
    settle: float,
    *,
    chunk: Optional[int] = None,
    progress: Any = True,
) -> Dict[str, list]:
    """The columns of the grid's rows, made on the cluster of ``client`` in chunks of
    ``chunk`` runs (default: about four chunks per worker thread)."""
    total = len(speeds)
    for a in axes:
        total *= len(a[-1])
    # The grid is checked here first, so that a bad axis is one clear error, not one per task.
    experiment.sweep(speeds, axes, settle, start=0, stop=0, threads=1)
    if chunk is None:
        threads = sum(client.nthreads().values()) or 1
        chunk = max(1, -(-total // (4 * threads)))
    if isinstance(chunk, bool) or not isinstance(chunk, int) or chunk < 1:
        raise ValueError("chunk must be a whole number from 1")
    starts = list(range(0, total, chunk))
    link = experiment.link()
    futures = [
        client.submit(_chunk, link, speeds, axes, settle, s, min(s + chunk, total), pure=False)
        for s in starts
    ]
    bar = None
    if progress is not False and starts:
        try:
            from tqdm.auto import tqdm

            bar = tqdm(total=total, unit="run")
        except ImportError:
            bar = None
    try:
        if bar is not None:
            from dask.distributed import as_completed

            sizes = {f.key: min(s + chunk, total) - s for f, s in zip(futures, starts)}
            for f in as_completed(futures):
                bar.update(sizes[f.key])
        parts = client.gather(futures)
    finally:
        if bar is not None:
            bar.close()
    columns: Dict[str, list] = {k: [] for k in parts[0]} if parts else {}
    if not parts:
        return experiment.sweep(speeds, axes, settle, start=0, stop=0, threads=1)
    for p in parts:
        for k, v in p.items():
            columns[k].extend(v)
    return columns
