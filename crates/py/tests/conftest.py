"""The CLI the Python runs are compared with: `CARAUSIUS_CLI`, or the workspace's release build."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("CARAUSIUS_CLI", str(ROOT / "target" / "release" / "carausius"))
    if not os.path.exists(path):
        subprocess.run(
            ["cargo", "build", "--release", "--locked", "-p", "carausius-cli"], cwd=ROOT, check=True
        )

    def run(*args, check=True):
        p = subprocess.run([path, *args], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"carausius {' '.join(args)}: {p.stderr}")
        return p

    return run
