"""Benchmarks of the Python package against the CLI, side by side in one run (scripts/test.sh
runs them after the tests; `python -m pytest crates/py/tests/bench_python_vs_cli.py -s`):

- a sweep of 1,000 runs × 30 s: Python within 1.1 × the CLI's time for the same grid, and on
  two workers at least 1.7 × as fast as on one;
- a 600 s run: Python within 1.2 × the CLI's time (CSV to /dev/null), its memory within 1.2 ×
  the trace's own size.

The machine's speed changes from second to second, so each is timed in alternating rounds
and the fastest of each compared.
"""

import os
import subprocess
import sys
import time

import carausius

ROUNDS = 3
GRID = dict(speeds=[10, 20, 30, 40, 50, 60, 70, 80, 90, 100], seeds=range(100), duration=30)


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def test_a_sweep_from_python_keeps_up_with_the_cli(cli, tmp_path):
    out = str(tmp_path / "sweep.csv")
    cli_args = ["sweep", "--speeds", "10:100:10", "--vary", "seed:0:100", "--duration", "30", "--out", out]
    times = {"cli": [], "python": [], "one worker": []}
    for _ in range(ROUNDS):
        times["cli"].append(timed(lambda: cli(*cli_args)))
        times["python"].append(timed(lambda: carausius.sweep(progress=False, **GRID)))
        times["one worker"].append(
            timed(lambda: carausius.sweep(progress=False, workers=1, **GRID))
        )
    best = {k: min(v) for k, v in times.items()}
    print(f"\n1,000 runs x 30 s, fastest of {ROUNDS}: " + ", ".join(f"{k} {v:.2f} s" for k, v in best.items()))
    print(f"python / cli {best['python'] / best['cli']:.3f}, one worker / two {best['one worker'] / best['python']:.2f}")
    if os.cpu_count() >= 2:
        assert best["one worker"] / best["python"] >= 1.7
    assert best["python"] <= 1.1 * best["cli"]


# The peak resident size of a fresh process (VmHWM: ru_maxrss would keep the forking
# parent's peak across exec) before and after a 600 s run.
MEMORY = """
import carausius

def peak():
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) * 1024

carausius.run(duration=1)
base = peak()
run = carausius.run(duration=600, sample=0.01)
print(peak() - base, run.nbytes)
"""


def test_a_long_run_from_python_keeps_up_with_the_cli_in_the_memory_of_its_trace(cli):
    link = carausius.link(duration=600)
    times = {"cli": [], "python": []}
    for _ in range(ROUNDS):
        times["cli"].append(timed(lambda: cli("run", "--url", link, "--csv", "/dev/null", "--summary")))
        times["python"].append(timed(lambda: carausius.run(link, sample=0.01)))
    best = {k: min(v) for k, v in times.items()}
    grown, trace = map(int, subprocess.run([sys.executable, "-c", MEMORY], capture_output=True, text=True, check=True).stdout.split())
    print(f"\n600 s run, fastest of {ROUNDS}: cli {best['cli']:.3f} s, python {best['python']:.3f} s")
    print(f"memory grown {grown / 2**20:.1f} MiB for a trace of {trace / 2**20:.1f} MiB ({grown / trace:.3f} x)")
    assert best["python"] <= 1.2 * best["cli"]
    assert grown <= 1.2 * trace
