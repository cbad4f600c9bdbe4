"""fuzzy.load / fuzzy.loads / fuzzy.build: a system from a file, from its text, and built in
code; the tipping problem of scikit-fuzzy's tutorial against scikit-fuzzy (a committed fixture,
and live when scikit-fuzzy is installed: CI requires it).

    python crates/python/tests/test_fuzzy_build.py   # rewrites fixtures/skfuzzy_tipping.json
"""

import io
import json
import pathlib

import numpy as np
import pytest

import fractrack
from fractrack import fuzzy

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[2]
FLL = ROOT / "fis" / "fuzzy-fopidf.fll"
FIXTURE = HERE / "fixtures" / "skfuzzy_tipping.json"

# The tipping problem as FLL text, written by hand: what tipping() builds in code.
TIPPING_FLL = """\
Engine: tipping
InputVariable: quality
  enabled: true
  range: 0 10
  lock-range: false
  term: poor Triangle 0 0 5
  term: average Triangle 0 5 10
  term: good Triangle 5 10 10
InputVariable: service
  enabled: true
  range: 0 10
  lock-range: false
  term: poor Triangle 0 0 5
  term: average Triangle 0 5 10
  term: good Triangle 5 10 10
OutputVariable: tip
  enabled: true
  range: 0 25
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid
  default: nan
  lock-previous: false
  term: low Triangle 0 0 13
  term: medium Triangle 0 13 25
  term: high Triangle 13 25 25
RuleBlock: rules
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if quality is poor or service is poor then tip is low
  rule: if service is average then tip is medium
  rule: if service is good or quality is good then tip is high
"""

# points (quality, service) inside and on the edges of the ranges
POINTS = [(6.5, 9.8), (0.0, 0.0), (10.0, 10.0), (3.0, 7.5), (5.0, 5.0), (8.2, 1.3), (2.5, 2.5), (9.9, 4.4)]


def tipping() -> fuzzy.System:
    """scikit-fuzzy's tipping problem, built in code as its tutorial builds it."""
    quality = fuzzy.Input("quality", (0, 10))
    service = fuzzy.Input("service", (0, 10))
    tip = fuzzy.Output("tip", (0, 25))
    for v in (quality, service):
        v["poor"] = fuzzy.triangle(0, 0, 5)
        v["average"] = fuzzy.triangle(0, 5, 10)
        v["good"] = fuzzy.triangle(5, 10, 10)
    tip["low"] = fuzzy.triangle(0, 0, 13)
    tip["medium"] = fuzzy.triangle(0, 13, 25)
    tip["high"] = fuzzy.triangle(13, 25, 25)
    rules = [
        fuzzy.Rule(quality["poor"] | service["poor"], tip["low"]),
        fuzzy.Rule(service["average"], tip["medium"]),
        fuzzy.Rule(service["good"] | quality["good"], tip["high"]),
    ]
    return fuzzy.build([quality, service], [tip], rules, name="tipping")


def skfuzzy_tipping(fuzz, points, samples):
    """scikit-fuzzy's answer with `samples` points in each universe: the tipping problem as
    its tutorial computes it with membership functions, ``interp_membership``, ``fmin`` /
    ``fmax`` and ``defuzz(..., "centroid")`` (the ``ctrl`` API does the same, but needs
    networkx, which scikit-fuzzy does not install)."""
    xq = np.linspace(0, 10, samples)
    xt = np.linspace(0, 25, samples)
    mf = {
        "poor": fuzz.trimf(xq, [0, 0, 5]),
        "average": fuzz.trimf(xq, [0, 5, 10]),
        "good": fuzz.trimf(xq, [5, 10, 10]),
    }
    low, medium, high = fuzz.trimf(xt, [0, 0, 13]), fuzz.trimf(xt, [0, 13, 25]), fuzz.trimf(xt, [13, 25, 25])
    out = []
    for a, b in points:
        q = {k: fuzz.interp_membership(xq, v, a) for k, v in mf.items()}
        s = {k: fuzz.interp_membership(xq, v, b) for k, v in mf.items()}
        w_low = np.fmax(q["poor"], s["poor"])
        w_high = np.fmax(s["good"], q["good"])
        agg = np.fmax(np.fmin(w_low, low), np.fmax(np.fmin(s["average"], medium), np.fmin(w_high, high)))
        out.append(float(fuzz.defuzz(xt, agg, "centroid")))
    return out


# universes of 2501 samples (tip: 0.01 apart): scikit-fuzzy's centroid integrates the linear
# interpolation of its samples, exact but for the kinks of the aggregated set that fall
# between two samples. At these points every kink lies on the 0.01 grid (the clipping levels
# have two decimals, so 13 w, 13 (1 − w), 25 − 12 w, 13 + 12 w do, and the terms cross at 6.5
# and 19), so the two agree to rounding (measured: 2e-13), while a coarse universe (51
# samples) is off by up to 2e-3.
SAMPLES = 2501
TOLERANCE = 1e-9


def test_built_in_code_equals_the_same_system_from_fll(tmp_path):
    built = tipping()
    text = fuzzy.loads(TIPPING_FLL)
    p = tmp_path / "tipping.fll"
    p.write_text(TIPPING_FLL)
    filed = fuzzy.load(p)
    assert built.to_fll() == text.to_fll() == filed.to_fll()
    q, s = np.meshgrid(np.linspace(-1, 11, 61), np.linspace(-1, 11, 61))
    a = built.evaluate(quality=q, service=s)["tip"]
    for other in (text, filed):
        np.testing.assert_array_equal(other.evaluate(quality=q, service=s)["tip"], a)
    # a rule as text is the same rule
    r = fuzzy.Rule("if quality is poor or service is poor then tip is low")
    assert r.text == fuzzy.Rule(
        fuzzy.Input("quality", (0, 1), {"poor": fuzzy.triangle(0, 0, 1)})["poor"]
        | fuzzy.Input("service", (0, 1), {"poor": fuzzy.triangle(0, 0, 1)})["poor"],
        fuzzy.Output("tip", (0, 1), {"low": fuzzy.triangle(0, 0, 1)})["low"],
    ).text


def test_tipping_against_scikit_fuzzy_fixture():
    fixture = json.loads(FIXTURE.read_text())
    assert fixture["samples"] == SAMPLES
    pts = [tuple(p[:2]) for p in fixture["points"]]
    assert pts == POINTS
    ours = tipping().evaluate(quality=[p[0] for p in pts], service=[p[1] for p in pts])["tip"]
    theirs = np.array([p[2] for p in fixture["points"]])
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=TOLERANCE)
    # the tutorial's point (19.85 exactly; its 1-wide universes give 19.847)
    one = tipping().evaluate(6.5, 9.8)["tip"]
    assert type(one) is float and abs(one - theirs[0]) < TOLERANCE


def test_the_fixture_is_what_scikit_fuzzy_gives():
    from conftest import reference

    fuzz = reference("skfuzzy")
    fixture = json.loads(FIXTURE.read_text())
    live = skfuzzy_tipping(fuzz, POINTS, SAMPLES)
    np.testing.assert_allclose(live, [p[2] for p in fixture["points"]], rtol=0, atol=1e-12)
    # and the sampling is what limits the agreement: coarser universes are further off
    coarse = skfuzzy_tipping(fuzz, POINTS, 51)
    ours = tipping().evaluate(quality=[p[0] for p in POINTS], service=[p[1] for p in POINTS])["tip"]
    assert np.max(np.abs(ours - live)) < np.max(np.abs(ours - np.array(coarse)))


def test_a_takagi_sugeno_system_with_weights_and_negation():
    x = fuzzy.Input("x", (0, 1), {"low": fuzzy.trapezoid(-np.inf, -np.inf, 0.2, 0.8), "high": fuzzy.triangle(0.2, 1, 1.8)})
    y = fuzzy.Output(
        "y", (0, 10), {"a": fuzzy.constant(2.0), "b": fuzzy.linear(5.0, 1.0)},
        defuzzifier="WeightedAverage", aggregation=None,
    )
    s = fuzzy.build(
        [x], [y], [fuzzy.Rule(x["low"], y["a"]), fuzzy.Rule(~x["low"], y["b"], weight=0.5)],
        name="ts", implication=None,
    )
    v = np.linspace(0, 1, 11)
    wl = np.clip((0.8 - v) / 0.6, 0, 1)
    w = np.array([wl, 0.5 * (1 - wl)])
    z = np.array([np.full_like(v, 2.0), 5.0 * v + 1.0])
    np.testing.assert_allclose(s.evaluate(v)["y"], (w * z).sum(0) / w.sum(0), rtol=1e-12)
    assert "rule: if x is not low then y is b with 0.5" in s.to_fll()


def test_build_errors_name_what_the_user_wrote():
    q = fuzzy.Input("quality", (0, 10), {"poor": fuzzy.triangle(0, 0, 5)})
    t = fuzzy.Output("tip", (0, 25), {"low": fuzzy.triangle(0, 0, 13)})
    with pytest.raises(fractrack.ArgumentError, match="no such term"):
        q["good"]
    with pytest.raises(fractrack.ArgumentError, match="2x"):
        fuzzy.Input("2x", (0, 1))
    with pytest.raises(fractrack.FuzzyError, match="Blob") as e:
        q["odd"] = fuzzy.Term("Blob", 1, 2)
        fuzzy.build([q], [t], [fuzzy.Rule(q["poor"], t["low"])])
    assert "fuzzy.build" in str(e.value)
    del q.terms["odd"]
    with pytest.raises(fractrack.FuzzyError, match="excellent"):
        fuzzy.build([q], [t], ["if quality is excellent then tip is low"])
    with pytest.raises(fractrack.ArgumentError, match="output"):
        fuzzy.Rule(q["poor"], q["poor"])
    with pytest.raises(fractrack.ArgumentError, match="Input"):
        fuzzy.build([t], [t], [])


def test_load_takes_paths_and_files_loads_takes_text(tmp_path):
    a = fuzzy.load(FLL)
    b = fuzzy.load(str(FLL))
    with open(FLL) as f:
        c = fuzzy.load(f)
    d = fuzzy.loads(FLL.read_text())
    e = fuzzy.loads(a.to_fis())  # the format from the first keyword
    f2 = fuzzy.load(io.StringIO(a.to_fcl()))
    for s in (b, c, d):
        assert s.to_fll() == a.to_fll()
    for s in (e, f2):
        np.testing.assert_allclose(s.evaluate(0.3, -0.7)["k_p"], a.evaluate(0.3, -0.7)["k_p"], rtol=1e-12)
    # text given to load is not taken for a file name
    with pytest.raises(fractrack.ArgumentError, match=r"fuzzy\.loads"):
        fuzzy.load(FLL.read_text())
    with pytest.raises(fractrack.ArgumentError, match="format"):
        fuzzy.loads("InputVariable: x\n")
    with pytest.raises(fractrack.FuzzyError, match="<text>"):
        fuzzy.loads("Engine: x\nInputVariable: 1x\n")
    with pytest.raises(fractrack.FuzzyError, match="nope.fll"):
        fuzzy.load(tmp_path / "nope.fll")


def _write_fixture():  # pragma: no cover - run by hand
    import skfuzzy

    values = skfuzzy_tipping(skfuzzy, POINTS, SAMPLES)
    FIXTURE.write_text(
        json.dumps(
            {
                "what": "scikit-fuzzy's tipping problem, tests/test_fuzzy_build.py (skfuzzy_tipping)",
                "skfuzzy": skfuzzy.__version__,
                "samples": SAMPLES,
                "points": [[a, b, v] for (a, b), v in zip(POINTS, values)],
            },
            indent=1,
        )
        + "\n"
    )


if __name__ == "__main__":  # pragma: no cover
    _write_fixture()
