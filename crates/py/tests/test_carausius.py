"""carausius from Python against the CLI: the same runs bit for bit, the same sweeps, the same
messages for bad input; and the Dask sweep against the local one."""

import csv
import io
import json
import pickle
import random

import numpy as np
import pandas as pd
import pytest

import carausius


def bits(a):
    """An array's bits, so that equal means bit for bit (−0 ≠ 0, NaN = NaN)."""
    a = np.ascontiguousarray(a)
    return a.view({8: np.uint64, 4: np.uint32, 1: np.uint8}[a.dtype.itemsize])


def cli_csv(cli, tmp_path, link, sample):
    out = tmp_path / "run.csv"
    fp = cli("run", "--url", link, "--csv", str(out), "--sample", str(sample), "--fingerprint")
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    return fp.stdout.strip(), rows[0], rows[1:]


def assert_same_as_cli(cli, tmp_path, link, sample=0.01):
    run = carausius.run(link, sample=sample)
    fingerprint, header, rows = cli_csv(cli, tmp_path, link, sample)
    assert run.fingerprint == fingerprint, link
    assert list(run.columns) == header
    assert len(run) == len(rows)
    for k, name in enumerate(header):
        a = run[name]
        text = [r[k] for r in rows]
        if a.dtype == np.bool_:
            b = np.array([t == "1" for t in text])
        else:
            b = np.array([float(t) for t in text]).astype(a.dtype)
        assert np.array_equal(bits(a), bits(b)), f"{link}: column {name}"


LINKS = [
    "v2",
    "v2&s=80&t=rough:1.5:12:7&st=random&seed=3",
    "v2&s=30&seed=4&t=obstacle:60:20:4&h=R2:1:0.5&load=off&at=2:off=1&at=3:g2=0.5",
    "http://127.0.0.1:8080/#v2&s=20&d=8&at=2:s=70&vs&v2&off=1",
]


@pytest.mark.parametrize("link", LINKS)
def test_a_run_is_the_clis_bit_for_bit(cli, tmp_path, link):
    assert_same_as_cli(cli, tmp_path, link)


def test_every_preset_is_the_clis_bit_for_bit(cli, tmp_path):
    fingerprints = json.loads(cli("fingerprints", "--random", "0").stdout)
    ids = [p["id"] for p in carausius.presets()]
    assert sorted(ids) == sorted(fingerprints)
    for p in carausius.presets():
        run = carausius.run(p["id"])
        assert run.link == p["link"]
        assert run.fingerprint == fingerprints[p["id"]], p["id"]
        assert carausius.run(p["link"]).fingerprint == run.fingerprint
    # Every column of two presets, sampled finely.
    for id in ("fig4a", "fig5"):
        assert_same_as_cli(cli, tmp_path, carausius.link(id), sample=0.005)


def random_link(r):
    """A random experiment as a link: speed, duration, seed, variability, terrain, start, a
    hold, the load condition and interventions."""
    parts = [
        "v2",
        f"s={r.choice([5, 10, 25.5, 40, 63.25, 100])}",
        f"d={r.choice([1, 2.5, 4, 6])}",
        f"seed={r.randrange(10**6)}",
        f"variability={r.choice([0, 0.5, 1, 2])}",
    ]
    parts.append(
        "t="
        + r.choice(
            ["flat", "rough:1.5:12:3", f"obstacle:{r.randint(20, 60)}:20:{r.choice([1, 4])}", "hole:40:30:2"]
        )
    )
    parts.append("st=" + r.choice(["default", "random", "contralateral-equal"]))
    if r.random() < 0.5:
        parts.append(f"h={r.choice(['L1', 'R2', 'L3'])}:{r.choice([0.5, 1.2])}:{r.choice([0.2, 0.6])}")
    if r.random() < 0.3:
        parts.append("load=off")
    if r.random() < 0.5:
        parts.append(f"at=0.7:off={r.choice(['1', '2,2c', '3', '4'])}")
    if r.random() < 0.5:
        parts.append(f"at=1.3:g{r.choice(['1', '2', '3c'])}={r.choice([0, 0.5, 2])}")
    if r.random() < 0.3:
        parts.append(f"at=1.8:s={r.choice([15, 90])}")
    return "&".join(parts)


def test_a_hundred_random_scenarios_are_the_clis(cli, tmp_path):
    r = random.Random(2026)
    for i in range(100):
        link = random_link(r)
        run = carausius.run(link, sample=0.05)
        fp = cli("run", "--url", link, "--fingerprint").stdout.strip()
        assert run.fingerprint == fp, link
        # The same experiment from its scenario dict.
        as_dict = json.loads(carausius.experiment(link).json())
        assert carausius.run(as_dict, sample=0.05).fingerprint == fp, link
        if i % 25 == 0:
            assert_same_as_cli(cli, tmp_path, link, sample=0.02)


def test_a_run_has_its_arrays_events_metrics_and_link(cli):
    run = carausius.run("fig4a", duration=12, sample=0.02)
    assert len(run) == 601 and run.t[-1] == 12.0
    assert run["L1_state"].dtype == np.int8 and run["supported"].dtype == np.bool_
    assert run["L1_shift1"].dtype == np.float32
    assert not run["t"].flags.writeable  # a view of the model's output, not a copy
    summary = json.loads(cli("run", "--url", run.link, "--summary", "--sample", "0.02").stdout)
    assert run.metrics == summary
    kinds = run.event_kinds()
    legs = run.event_legs()
    lifts = (kinds == "lift_off") & (legs == "R2")
    assert lifts.sum() > 3
    assert np.all(np.diff(run.events["t"]) >= 0)
    df = run.to_pandas()
    assert df.shape == (601, len(run.columns))
    ev = run.events_to_pandas()
    assert set(ev["kind"]) <= set(kinds) and "touch_down" in set(ev["kind"])
    assert "0 samples" not in repr(run)


BAD = [
    # (experiment, keyword arguments, what the message must name)
    ("v2&s=abc", {}, "s=abc: not a number"),
    ("garbage", {}, "no version marker"),
    ("v9&s=1", {}, "link version v9"),
    ("v2&s=400", {}, "s"),
    ("v2&t=obstacle:60:20:40", {}, "height"),
    ({"speed": 400}, {}, "speed must be between 0 and 100"),
    ({"speed": "fast"}, {}, "speed: invalid type"),
    ({"coordination": {"rule1": {"gain": "x"}}}, {}, "coordination.rule1"),
    ({"sped": 40}, {}, "unknown field `sped`"),
    ({"holds": [{"leg": "R7", "start": 1, "duration": 1}]}, {}, "holds[0].leg"),
    (None, {"duration": -1}, "duration must be between"),
    (None, {"duration": "long"}, "duration must be a number"),
    (None, {"speed": True}, "speed must be a number"),
    (None, {"seed": -3}, "seed must be a whole number"),
    (None, {"sample": 0}, "sample interval must be between"),
    ("fig9", {}, "no version marker"),
    (42, {}, "experiment must be"),
    ("v2", {"side": "c"}, "side must be a or b"),
]


@pytest.mark.parametrize("experiment,kwargs,says", BAD)
def test_bad_input_raises_value_error_naming_the_field(experiment, kwargs, says):
    with pytest.raises(ValueError) as e:
        carausius.run(experiment, **kwargs)
    assert says in str(e.value)


def test_bad_input_gets_the_clis_message(cli, tmp_path):
    for link in ["v2&s=abc", "garbage", "v2&t=obstacle:60:20:40&g1=-4"]:
        with pytest.raises(ValueError) as e:
            carausius.run(link)
        p = cli("run", "--url", link, check=False)
        assert p.returncode == 2
        assert p.stderr.strip() == f"error: --url: {e.value}"
    for scenario in [{"speed": 400}, {"speed": "fast"}, {"start": {"kind": "sideways"}}]:
        path = tmp_path / "s.json"
        path.write_text(json.dumps(scenario))
        with pytest.raises(ValueError) as e:
            carausius.run(scenario)
        p = cli("run", "--scenario", str(path), check=False)
        assert p.returncode == 2
        message = str(e.value)
        if message.startswith("not a scenario: "):
            expected = f"error: --scenario: {path} is {message}"
        else:
            expected = f"error: {message}"
        assert p.stderr.strip() == expected
    with pytest.raises(ValueError) as e:
        carausius.run(duration=5000)
    assert str(e.value) in cli("run", "--duration", "5000", check=False).stderr


def test_link_presets_and_schema():
    assert carausius.link(speed=30) == "v2&s=30"
    assert carausius.link("fig3a", base="http://127.0.0.1:8080/").startswith("http://127.0.0.1:8080/#v2")
    ids = [p["id"] for p in carausius.presets()]
    assert "fig3a" in ids and "fig4a" in ids
    schema = carausius.scenario_schema()
    assert schema["properties"]["speed"]["maximum"] == 100
    assert schema["properties"]["speed"]["default"] == json.loads(carausius.Experiment().json())["speed"]
    assert schema["additionalProperties"] is False
    gain = schema["properties"]["coordination"]["properties"]["rule1"]["properties"]["gain"]
    assert gain["minimum"] == 0 and "maximum" in gain
    e = carausius.experiment("fig4a")
    assert pickle.loads(pickle.dumps(e)) == e


def test_a_sweep_is_the_clis_sweep(cli, tmp_path):
    out = tmp_path / "sweep.csv"
    cli(
        "sweep", "--speeds", "20:80:4", "--vary", "seed:3:3", "--vary", "start:default,random",
        "--duration", "8", "--settle", "2", "--out", str(out),
    )
    want = pd.read_csv(out, keep_default_na=False, dtype=str)
    calls = []
    got = carausius.sweep(
        speeds=[20, 40, 60, 80], seeds=[3, 4, 5], starts=["default", "random"],
        duration=8, settle=2, progress=calls.append,
    )
    assert len(got) == len(want) == 24
    assert calls and calls[-1] == 24
    assert list(got["link"]) == list(want["link"])
    assert list(got["seed"]) == [3, 3, 4, 4, 5, 5] * 4
    assert list(got["start"]) == ["default", "random"] * 12
    for name in want.columns[4:-1]:
        if name == "gait":
            assert list(got[name]) == list(want[name])
            continue
        w = np.array([float(x) if x != "" else np.nan for x in want[name]])
        g = got[name].to_numpy(dtype=float)
        assert np.array_equal(bits(g), bits(w)), name


def test_sweep_axes_are_checked():
    for kwargs, says in [
        ({"speeds": [10, 400]}, "speeds: 400 is not between 0 and 100"),
        ({"gains": {"9": [0, 1]}}, "PATH must be one of"),
        ({"gains": {"1": [0, 99]}}, "gains must be between"),
        ({"seeds": [-1]}, "seeds must be whole numbers"),
        ({"terrains": ["lava"]}, "terrain"),
        ({"starts": ["sideways"]}, "start must be"),
        ({"speeds": ["fast"]}, "speeds must be numbers"),
        ({"settle": "x"}, "settle must be a number"),
    ]:
        with pytest.raises(ValueError) as e:
            carausius.sweep(duration=1, progress=False, **kwargs)
        assert says in str(e.value), kwargs


def test_a_dask_sweep_equals_the_local_sweep():
    distributed = pytest.importorskip("dask.distributed")
    grid = dict(
        speeds=[15, 45, 75], seeds=range(4), gains={"2": [0.5, 1.0]}, duration=6, settle=2,
        progress=False,
    )
    local = carausius.sweep(**grid)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None,
        processes=True,
    ) as cluster, distributed.Client(cluster) as client:
        remote = carausius.sweep(client=client, chunk=5, **grid)
        workers = {w for w in client.run(lambda: 1)}
    assert len(workers) == 2
    assert len(local) == 24
    pd.testing.assert_frame_equal(local, remote)
