#!/usr/bin/env python3
"""Reference values for the paper's fuzzy gain scheduler (docs/control.md §2.2, Table I).

Writes crates/formats/tests/data/fuzzy_fopidf_reference.json with, on a grid of inputs that
includes every term peak, every crossing of neighbouring terms and inputs beyond the ranges:

  exact      the centroid of the aggregated output set over the output's range, computed
             exactly in rational arithmetic (fractions.Fraction): the aggregated set is
             piecewise linear, every breakpoint (term vertex, clipping level, crossing of two
             clipped terms) is found, and each linear piece is integrated in closed form.
             Cross-checked against scikit-fuzzy's piecewise-linear centroid sampled on a
             grid that contains all these breakpoints.
  fuzzylite  pyfuzzylite's value with `Centroid 1000` (midpoint rule, 1000 midpoints), from an
             engine built here from the spec (not from our files), cross-checked against the
             same rule evaluated in rational arithmetic.
  matlab101  MATLAB's rule: the aggregated set sampled at linspace(min, max, 101) (both ends
             included), centroid = sum(x mu) / sum(mu), in rational arithmetic and with numpy.

It also loads the shipped fis/fuzzy-fopidf.fll with pyfuzzylite and checks that it gives the
fuzzylite values (pyfuzzylite 8 has no FIS importer: the Rust tests check that the .fis reads
as the same system), and times pyfuzzylite evaluations.

Usage: python3 tools/fuzzy_reference.py   (from the repository root; needs pyfuzzylite,
scikit-fuzzy (which imports scipy), numpy: pip install pyfuzzylite scikit-fuzzy scipy numpy packaging)
"""
import json
import math
import os
import sys
import time
from fractions import Fraction as F

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "crates", "formats", "tests", "data", "fuzzy_fopidf_reference.json")

TERMS = ["NG", "N", "Z", "P", "PG"]
# (name, min, max) with the decimal strings used in the shipped files.
INPUTS = [("e_v", "-1", "1"), ("e_omega", "-2", "2")]
OUTPUTS = [("k_p", "0", "20"), ("k_i", "0", "3"), ("k_d", "0", "0.7")]

# Table I: row = e_v term, column = e_omega term, cell = K_P / K_I / K_D terms.
TABLE = [
    ["NG/NG/PG", "NG/NG/PG", "NG/NG/PG", "N/N/P", "Z/Z/Z"],
    ["NG/NG/PG", "NG/NG/PG", "N/N/P", "Z/Z/Z", "P/P/N"],
    ["NG/NG/PG", "N/N/P", "Z/Z/Z", "P/P/N", "PG/PG/NG"],
    ["N/N/P", "Z/Z/Z", "P/P/N", "PG/PG/NG", "PG/PG/NG"],
    ["Z/Z/Z", "P/P/N", "PG/PG/NG", "PG/PG/NG", "PG/PG/NG"],
]
RULES = [
    (TERMS[i], TERMS[j], tuple(TABLE[i][j].split("/")))
    for i in range(5)
    for j in range(5)
]


def peaks(lo, hi):
    """Five evenly spaced peaks over [lo, hi], exact."""
    lo, hi = F(lo), F(hi)
    return [lo + (hi - lo) * k / 4 for k in range(5)]


# ---------------------------------------------------------------------------------------------
# Exact rational model
# ---------------------------------------------------------------------------------------------

def input_membership(lo, hi, k, x):
    """Term k (0..4) of an input: triangles, the outer two as shoulders staying at 1 beyond."""
    p = peaks(lo, hi)
    h = p[1] - p[0]
    c = p[k]
    if k == 0 and x <= c:
        return F(1)
    if k == 4 and x >= c:
        return F(1)
    d = abs(x - c)
    return max(F(0), 1 - d / h)


def output_membership(lo, hi, k, y):
    """Term k of an output: triangle of half-width one spacing centred on peak k. (Inside the
    output range a triangle and a shoulder at the ends coincide.)"""
    p = peaks(lo, hi)
    h = p[1] - p[0]
    return max(F(0), 1 - abs(y - p[k]) / h)


def firing(ev, ew):
    """Activation degree of each rule (AND = min)."""
    out = []
    for a, b, cons in RULES:
        wa = input_membership(*INPUTS[0][1:], TERMS.index(a), ev)
        wb = input_membership(*INPUTS[1][1:], TERMS.index(b), ew)
        out.append((min(wa, wb), cons))
    return out


def clipped_terms(fired, o):
    """(degree, term index) per output term: aggregation = max of min(degree, term)."""
    level = {}
    for w, cons in fired:
        k = TERMS.index(cons[o])
        level[k] = max(level.get(k, F(0)), w)
    return [(w, k) for k, w in sorted(level.items()) if w > 0]


def aggregated(clipped, lo, hi, y):
    m = F(0)
    for w, k in clipped:
        m = max(m, min(w, output_membership(lo, hi, k, y)))
    return m


def breakpoints(clipped, lo, hi):
    """Every point where the aggregated set may change slope."""
    lo_f, hi_f = F(lo), F(hi)
    p = peaks(lo, hi)
    h = p[1] - p[0]
    pts = {lo_f, hi_f}
    lines = []  # (slope, intercept, start, end) of every linear piece of every clipped term
    for w, k in clipped:
        c = p[k]
        a, b = c - h, c + h
        pts.update([a, c, b])
        # where the rising and falling edges reach the clipping level w
        r, f = a + w * h, b - w * h
        pts.update([r, f])
        lines.append((1 / h, -a / h, a, r))
        lines.append((F(0), w, r, f))
        lines.append((-1 / h, b / h, f, b))
    # crossings of two pieces of different terms
    for i in range(len(lines)):
        for j in range(i + 1, len(lines)):
            s1, i1, a1, b1 = lines[i]
            s2, i2, a2, b2 = lines[j]
            if s1 != s2:
                x = (i2 - i1) / (s1 - s2)
                if max(a1, a2) <= x <= min(b1, b2):
                    pts.add(x)
    return sorted(x for x in pts if lo_f <= x <= hi_f)


def exact_centroid(clipped, lo, hi):
    xs = breakpoints(clipped, lo, hi)
    area, moment = F(0), F(0)
    for a, b in zip(xs, xs[1:]):
        ma, mb = aggregated(clipped, lo, hi, a), aggregated(clipped, lo, hi, b)
        # on [a, b] the set is linear (all breakpoints are in xs): check at the midpoint
        mid = (a + b) / 2
        assert aggregated(clipped, lo, hi, mid) == (ma + mb) / 2, "missed a breakpoint"
        area += (b - a) * (ma + mb) / 2
        moment += (b - a) * (ma * (2 * a + b) + mb * (a + 2 * b)) / 6
    return (moment / area) if area > 0 else None


def sampled_centroid(clipped, xs, lo, hi):
    num = sum(x * aggregated(clipped, lo, hi, x) for x in xs)
    den = sum(aggregated(clipped, lo, hi, x) for x in xs)
    return (num / den) if den > 0 else None


def midpoints(lo, hi, n):
    lo, hi = F(lo), F(hi)
    return [lo + (i + F(1, 2)) * (hi - lo) / n for i in range(n)]


def linspace(lo, hi, n):
    lo, hi = F(lo), F(hi)
    return [lo + i * (hi - lo) / (n - 1) for i in range(n)]


# ---------------------------------------------------------------------------------------------
# Independent cross-check with scikit-fuzzy (floating point, piecewise-linear centroid)
# ---------------------------------------------------------------------------------------------

def skfuzzy_centroid(ev, ew, o, extra_points):
    import skfuzzy as fuzz

    _, lo, hi = OUTPUTS[o]
    lo, hi = float(lo), float(hi)
    y = np.union1d(np.linspace(lo, hi, 2001), np.array([float(v) for v in extra_points]))
    iv = [(float(a), float(b)) for _, a, b in INPUTS]

    def in_mf(var, k, x):
        lo_i, hi_i = iv[var]
        p = np.linspace(lo_i, hi_i, 5)
        h = p[1] - p[0]
        xa = np.array([x])
        if k == 0:
            return float(fuzz.trapmf(xa, [-1e300, -1e300, p[0], p[0] + h])[0])
        if k == 4:
            return float(fuzz.trapmf(xa, [p[4] - h, p[4], 1e300, 1e300])[0])
        return float(fuzz.trimf(xa, [p[k] - h, p[k], p[k] + h])[0])

    p = np.linspace(lo, hi, 5)
    h = p[1] - p[0]
    agg = np.zeros_like(y)
    for a, b, cons in RULES:
        w = min(in_mf(0, TERMS.index(a), ev), in_mf(1, TERMS.index(b), ew))
        k = TERMS.index(cons[o])
        mf = fuzz.trimf(y, [p[k] - h, p[k], p[k] + h])
        agg = np.fmax(agg, np.fmin(w, mf))
    return float(fuzz.defuzz(y, agg, "centroid"))


# ---------------------------------------------------------------------------------------------
# pyfuzzylite engine built from the spec
# ---------------------------------------------------------------------------------------------

def pyfuzzylite_engine(resolution=1000):
    import fuzzylite as fl

    def fmt(v):
        return float(v)

    inputs = []
    for name, lo, hi in INPUTS:
        p = [fmt(v) for v in peaks(lo, hi)]
        h = p[1] - p[0]
        terms = [fl.Trapezoid("NG", -fl.inf, -fl.inf, p[0], p[0] + h)]
        terms += [fl.Triangle(TERMS[k], p[k] - h, p[k], p[k] + h) for k in (1, 2, 3)]
        terms += [fl.Trapezoid("PG", p[4] - h, p[4], fl.inf, fl.inf)]
        inputs.append(fl.InputVariable(name=name, minimum=fmt(lo), maximum=fmt(hi), terms=terms))
    outputs = []
    for name, lo, hi in OUTPUTS:
        p = [fmt(v) for v in peaks(lo, hi)]
        h = p[1] - p[0]
        terms = [fl.Triangle(TERMS[k], p[k] - h, p[k], p[k] + h) for k in range(5)]
        outputs.append(
            fl.OutputVariable(
                name=name,
                minimum=fmt(lo),
                maximum=fmt(hi),
                lock_range=False,
                lock_previous=False,
                default_value=fl.nan,
                aggregation=fl.Maximum(),
                defuzzifier=fl.Centroid(resolution),
                terms=terms,
            )
        )
    rules = [
        fl.Rule.create(
            f"if e_v is {a} and e_omega is {b} then k_p is {c[0]} and k_i is {c[1]} and k_d is {c[2]}"
        )
        for a, b, c in RULES
    ]
    engine = fl.Engine(
        name="fuzzy_fopidf",
        input_variables=inputs,
        output_variables=outputs,
        rule_blocks=[
            fl.RuleBlock(
                name="table_1",
                conjunction=fl.Minimum(),
                disjunction=fl.Maximum(),
                implication=fl.Minimum(),
                activation=fl.General(),
                rules=rules,
            )
        ],
    )
    return engine


def evaluate(engine, ev, ew):
    engine.input_variable("e_v").value = ev
    engine.input_variable("e_omega").value = ew
    engine.process()
    return [float(np.asarray(engine.output_variable(n).value).squeeze()) for n, _, _ in OUTPUTS]


# ---------------------------------------------------------------------------------------------

def grid():
    ev = [-3.0, -1.5, -1.0, -0.875, -0.75, -0.6, -0.5, -0.3, -0.25, -0.1, 0.0, 0.1, 0.2,
          0.25, 0.37, 0.5, 0.6, 0.75, 0.9, 1.0, 1.2, 2.0]
    ew = [-5.0, -2.5, -2.0, -1.7, -1.5, -1.0, -0.7, -0.5, 0.0, 0.2, 0.5, 0.9, 1.0, 1.3,
          1.5, 2.0, 2.5, 4.0]
    pts = [(a, b) for a in ev for b in ew]
    rng = np.random.default_rng(20240611)
    pts += [(float(a), float(b)) for a, b in zip(rng.uniform(-1.2, 1.2, 60), rng.uniform(-2.4, 2.4, 60))]
    return pts


def main():
    import fuzzylite as fl

    engine = pyfuzzylite_engine(1000)
    rows = []
    worst = {"skfuzzy_vs_exact": 0.0, "fuzzylite_vs_rational_midpoint": 0.0,
             "numpy101_vs_rational101": 0.0, "fuzzylite_vs_exact": 0.0, "matlab101_vs_exact": 0.0}
    for index, (ev, ew) in enumerate(grid()):
        fired = firing(F(ev), F(ew))
        fl_vals = evaluate(engine, ev, ew)
        row = {"e_v": ev, "e_omega": ew, "exact": {}, "fuzzylite1000": {}, "matlab101": {}}
        for o, (name, lo, hi) in enumerate(OUTPUTS):
            clipped = clipped_terms(fired, o)
            ex = exact_centroid(clipped, lo, hi)
            assert ex is not None, "no rule fired: impossible with shoulders"
            exf = float(ex)
            sk = skfuzzy_centroid(ev, ew, o, breakpoints(clipped, lo, hi))
            # the rational midpoint rule is slow: cross-check pyfuzzylite on every 7th point
            mid = (float(sampled_centroid(clipped, midpoints(lo, hi, 1000), lo, hi))
                   if index % 7 == 0 else fl_vals[o])
            m101 = float(sampled_centroid(clipped, linspace(lo, hi, 101), lo, hi))
            # numpy version of MATLAB's rule on float linspace
            ys = np.linspace(float(lo), float(hi), 101)
            mu = np.array([float(aggregated(clipped, lo, hi, F(float(y)))) for y in ys])
            m101_np = float((ys * mu).sum() / mu.sum())
            width = float(F(hi) - F(lo))
            worst["skfuzzy_vs_exact"] = max(worst["skfuzzy_vs_exact"], abs(sk - exf) / width)
            worst["fuzzylite_vs_rational_midpoint"] = max(
                worst["fuzzylite_vs_rational_midpoint"], abs(fl_vals[o] - mid) / width)
            worst["numpy101_vs_rational101"] = max(
                worst["numpy101_vs_rational101"], abs(m101_np - m101) / width)
            worst["fuzzylite_vs_exact"] = max(worst["fuzzylite_vs_exact"], abs(fl_vals[o] - exf) / width)
            worst["matlab101_vs_exact"] = max(worst["matlab101_vs_exact"], abs(m101 - exf) / width)
            row["exact"][name] = exf
            row["fuzzylite1000"][name] = fl_vals[o]
            row["matlab101"][name] = m101
        rows.append(row)

    for k, v in worst.items():
        print(f"max |difference| / range width, {k}: {v:.3e}")
    assert worst["skfuzzy_vs_exact"] < 1e-12
    assert worst["fuzzylite_vs_rational_midpoint"] < 1e-12
    assert worst["numpy101_vs_rational101"] < 1e-12

    # The shipped files must be the same system.
    # (pyfuzzylite 8 has no FIS importer: the .fis file is checked by the Rust tests.)
    for path, importer in [("fis/fuzzy-fopidf.fll", fl.FllImporter())]:
        full = os.path.join(ROOT, path)
        if not os.path.exists(full):
            print(f"{path}: absent, not checked")
            continue
        shipped = importer.from_string(open(full).read())
        for out in shipped.output_variables:
            out.defuzzifier = fl.Centroid(1000)
        d = 0.0
        for row in rows:
            got = evaluate(shipped, row["e_v"], row["e_omega"])
            d = max(d, max(abs(g - row["fuzzylite1000"][n]) for g, (n, _, _) in zip(got, OUTPUTS)))
        print(f"{path} with pyfuzzylite, Centroid 1000: max |difference| to the fixture {d:.3e}")
        assert d < 1e-12, path

    # Speed of pyfuzzylite on this machine (one evaluation at a time, as a controller would).
    pts = grid()
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < 3.0:
        ev, ew = pts[n % len(pts)]
        evaluate(engine, ev, ew)
        n += 1
    dt = time.perf_counter() - t0
    speed = n / dt
    print(f"pyfuzzylite {fl.__version__}, Centroid 1000, scalar: {speed:.0f} evaluations/s "
          f"({1e6 / speed:.0f} us each, {n} evaluations in {dt:.2f} s)")
    # Vectorised: all grid points at once.
    ev = np.array([p[0] for p in pts] * 20)
    ew = np.array([p[1] for p in pts] * 20)
    t0 = time.perf_counter()
    evaluate_vec = engine
    evaluate_vec.input_variable("e_v").value = ev
    evaluate_vec.input_variable("e_omega").value = ew
    evaluate_vec.process()
    dt = time.perf_counter() - t0
    print(f"pyfuzzylite vectorised over {len(ev)} inputs: {len(ev) / dt:.0f} evaluations/s")

    doc = {
        "description": "Paper's fuzzy gain scheduler (docs/control.md 2.2, Table I): centroids of "
                       "k_p, k_i, k_d. exact: rational-arithmetic closed form; fuzzylite1000: "
                       f"pyfuzzylite {fl.__version__} Centroid 1000 (midpoint rule); matlab101: "
                       "sum(x mu)/sum(mu) over linspace(min,max,101). Generated by "
                       "tools/fuzzy_reference.py.",
        "inputs": [n for n, _, _ in INPUTS],
        "outputs": [n for n, _, _ in OUTPUTS],
        "points": rows,
    }
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print(f"wrote {len(rows)} points to {os.path.relpath(OUT, ROOT)}")


if __name__ == "__main__":
    sys.exit(main())
