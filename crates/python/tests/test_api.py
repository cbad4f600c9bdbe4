import math
import os
import pathlib
import signal
import threading
import time

import numpy as np
import pytest

import fractrack
from fractrack._tables import equal

LINE = {"trajectory": {"kind": "line"}, "controller": {"kind": "pid"}, "simulation": {"duration": 0.2, "output_every": 10}}

STUDY = """
[study]
name = "small"
seed = 7
replicates = 3
rank_by = "iae"

[grid]
trajectory = ["line", "circle"]
controller = ["pid", "fuzzy-fopidf"]
"simulation.duration" = [0.3]

[random]
"robot.mass" = { dist = "uniform", low = 3.5, high = 4.5 }
"""


def test_run_from_dict_text_and_path_agree(tmp_path):
    a = fractrack.run(LINE)
    text = "[trajectory]\nkind = \"line\"\n[controller]\nkind = \"pid\"\n[simulation]\nduration = 0.2\noutput_every = 10\n"
    b = fractrack.run(text)
    p = tmp_path / "s.toml"
    p.write_text(text)
    c = fractrack.run(p)
    assert len(a.timeseries["t"]) == 21
    for r in (b, c):
        assert r.metrics == a.metrics
        for k in a.timeseries:
            np.testing.assert_array_equal(r.timeseries[k], a.timeseries[k])
    assert a.scenario["simulation"]["output_every"] == 10
    assert a.units["t"] == "s" and a.controller == "pid" and a.trajectory == "line"
    # the filled-in scenario runs again to the same result
    d = fractrack.run(a.scenario)
    np.testing.assert_array_equal(d.timeseries["e"], a.timeseries["e"])


def test_run_equals_the_cli_timeseries(tmp_path, root):
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
    exe = target / "release" / "fractrack"
    if not exe.exists():
        exe = target / "debug" / "fractrack"
    if not exe.exists():
        pytest.skip("no fractrack binary built")
    import csv
    import json
    import subprocess

    p = tmp_path / "s.toml"
    p.write_text("[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"fuzzy-fopidf\"\n[simulation]\nduration = 0.5\n")
    subprocess.run([str(exe), "run", str(p), "--out", str(tmp_path / "o")], check=True, capture_output=True)
    r = fractrack.run(p)
    with open(tmp_path / "o" / "timeseries.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == list(r.timeseries)
    cols = np.array(rows[1:], dtype=float).T
    for name, col in zip(rows[0], cols):
        np.testing.assert_array_equal(col, r.timeseries[name], err_msg=name)
    m = json.loads((tmp_path / "o" / "metrics.json").read_text())["runs"][0]["metrics"]
    assert m == r.metrics


def test_errors_name_key_and_value():
    with pytest.raises(fractrack.ScenarioError, match="mass") as e:
        fractrack.run({**LINE, "robot": {"mass": -1.0}})
    assert isinstance(e.value, ValueError) and isinstance(e.value, fractrack.FractrackError)
    with pytest.raises(fractrack.ScenarioError, match="spiral"):
        fractrack.run({"trajectory": {"kind": "spiral"}, "controller": {"kind": "pid"}})
    with pytest.raises(fractrack.FractrackError, match="nope.toml"):
        fractrack.run(pathlib.Path("nope.toml"))
    with pytest.raises(fractrack.ArgumentError, match="scenario"):
        fractrack.run(3)  # type: ignore[arg-type]
    with pytest.raises(fractrack.FracError, match="1.5"):
        fractrack.frac.apply(np.ones(3), 1e-3, "integral", order=1.5)
    with pytest.raises(fractrack.ArgumentError, match="centroid"):
        fractrack.fuzzy.load(pathlib.Path(__file__).parents[3] / "fis/fuzzy-fopidf.fll", centroid="midpoint")


def test_ctrl_c_interrupts_a_long_run():
    long = {"trajectory": {"kind": "lemniscate"}, "controller": {"kind": "fuzzy-fopidf"}, "simulation": {"duration": 3000.0}}
    _interrupted(lambda: fractrack.run(long))


def _interrupted(call):
    """`call` raises KeyboardInterrupt soon after a SIGINT half a second in."""
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        call()
    assert time.monotonic() - t0 < 60


def test_study_equals_the_merge_of_its_shards():
    whole = fractrack.study(STUDY)
    assert whole.runs.rows == 12 and whole.summary is not None and whole.ranking is not None
    assert whole.runs["seed"].dtype == np.uint64
    assert whole.runs["status"] == ["ok"] * 12
    parts = [fractrack.study(STUDY, shard=(k, 5)) for k in range(5)]
    assert parts[0].summary is None and parts[0].runs.rows == 3
    merged = fractrack.merge(parts)
    for name in ("runs", "failures", "summary", "ranking"):
        assert equal(getattr(whole, name), getattr(merged, name)), name
    # independent of the thread count
    one = fractrack.study(STUDY, threads=1)
    assert equal(one.summary, whole.summary)
    with pytest.raises(fractrack.StudyError, match="shard"):
        fractrack.merge(parts[:4])


def test_study_errors_name_the_key():
    with pytest.raises(fractrack.StudyError, match="replicates"):
        fractrack.study(STUDY.replace("replicates = 3", "replicates = -3"))


def test_fuzzy_broadcasts_and_round_trips(root, tmp_path):
    s = fractrack.fuzzy.load(root / "fis/fuzzy-fopidf.fll")
    assert [n for n, _, _ in s.inputs] == ["e_v", "e_omega"]
    ev = np.linspace(-1, 1, 7)[:, None]
    ew = np.linspace(-2, 2, 5)[None, :]
    out = s.evaluate(e_v=ev, e_omega=ew)
    assert out["k_p"].shape == (7, 5)
    pos = s.evaluate(ev, ew)
    np.testing.assert_array_equal(pos["k_i"], out["k_i"])
    assert isinstance(s.evaluate(0.0, 0.0)["k_p"], float)
    p = tmp_path / "s.fis"
    p.write_text(s.to_fis())
    again = fractrack.fuzzy.load(p).evaluate(e_v=ev, e_omega=ew)
    np.testing.assert_allclose(again["k_d"], out["k_d"], rtol=1e-12)
    (tmp_path / "s.fll").write_text(s.to_fll())
    np.testing.assert_allclose(fractrack.fuzzy.load(tmp_path / "s.fll").evaluate(ev, ew)["k_p"], out["k_p"], rtol=1e-12)
    with pytest.raises(fractrack.ArgumentError, match="e_omega"):
        s.evaluate(e_v=np.array([0.0, np.nan]), e_omega=[0.0, 0.0]) if False else s.evaluate(e_v=0.0)
    with pytest.raises(fractrack.ArgumentError, match="point 1"):
        s.evaluate(e_v=np.array([0.0, np.nan]), e_omega=0.0)


def _mittag_leffler(alpha: float, z: float, terms: int = 200) -> float:
    total = 0.0
    for k in range(terms):
        term = math.exp(k * math.log(abs(z)) - math.lgamma(alpha * k + 1)) if z != 0 else (1.0 if k == 0 else 0.0)
        total += term * (1 if z >= 0 or k % 2 == 0 else -1)
    return total


def test_default_method_against_closed_forms():
    method = "soe"
    dt = 1e-3
    t = np.arange(2001) * dt
    # I^λ[1] = t^λ / Γ(λ+1)
    for lam in (0.3, 0.5, 0.85):
        y = fractrack.frac.apply(np.ones_like(t), dt, "integral", order=lam, method=method)
        exact = t**lam / math.gamma(lam + 1)
        assert np.max(np.abs(y - exact)) < 1e-8, lam
    # D^μ[t] = t^(1-μ) / Γ(2-μ)
    for mu in (0.5, 0.75):
        y = fractrack.frac.apply(t, dt, "derivative", order=mu, method=method)
        exact = t ** (1 - mu) / math.gamma(2 - mu)
        assert np.max(np.abs(y - exact)[1:]) < 1e-6, mu


def test_filter_step_is_one_minus_mittag_leffler():
    # N/(s^λ + N) of a unit step: 1 − E_λ(−N t^λ), at two sampling periods
    lam, n = 0.75, 1.0
    errs = []
    for dt in (1e-2, 1e-3):
        t = np.arange(int(round(2.0 / dt)) + 1) * dt
        y = fractrack.frac.apply(np.ones_like(t), dt, "filter", order=lam, n=n)
        exact = np.array([1 - _mittag_leffler(lam, -n * x**lam) for x in t])
        errs.append(np.max(np.abs(y - exact)))
    assert max(errs) < 1e-8, errs


def test_fopidf_at_order_one_is_the_discrete_pid():
    dt, n = 1e-3, 100.0
    rng = np.random.default_rng(1)
    e = np.cumsum(rng.normal(size=500)) * 1e-2
    u = fractrack.frac.fopidf(e, dt, kp=2.0, ki=3.0, kd=0.5, lam=1, mu=1, lambda_f=1, n=n)
    i = f = 0.0
    ref = []
    for k in range(len(e)):
        if k > 0:
            i += dt * (e[k] + e[k - 1]) / 2
            f = (f + n * (e[k] - e[k - 1])) / (1 + n * dt)
        else:
            f = n * e[0] / (1 + n * dt)
        ref.append(2.0 * e[k] + 3.0 * i + 0.5 * f)
    np.testing.assert_allclose(u, ref, rtol=1e-12, atol=1e-12)


def test_to_pandas_when_installed():
    pd = pytest.importorskip("pandas")
    r = fractrack.run(LINE)
    df = r.to_pandas()
    assert list(df.columns) == list(r.timeseries) and len(df) == 21
    s = fractrack.study(STUDY)
    assert isinstance(s.summary.to_pandas(), pd.DataFrame)


def test_stubs_name_what_the_module_has():
    import re

    stub = (pathlib.Path(fractrack.__file__).parent / "_fractrack.pyi").read_text()
    names = re.findall(r"^(?:def|class) (\w+)", stub, flags=re.M)
    assert len(names) > 15
    for n in names:
        assert hasattr(fractrack._fractrack, n), n
    public = [n for n in dir(fractrack._fractrack) if not n.startswith("__")]
    for n in public:
        assert n in names, f"{n} has no stub"


def test_ctrl_c_interrupts_a_long_study():
    long = STUDY.replace('"simulation.duration" = [0.3]', '"simulation.duration" = [2000.0]')
    _interrupted(lambda: fractrack.study(long))
