#!/usr/bin/env python3
"""Reference values for the study engine's statistics and seeds (docs/studies.md §1, §3).

Writes crates/study/tests/fixtures/study_reference.json, which tests/stats_reference.rs and
tests/seeds_reference.rs compare with (the Rust tests never run Python):

  t_quantiles  scipy.stats.t.ppf(p, df)
  summaries    numpy: mean, std(ddof=1), percentile(x, [50, 5, 95]) (method "linear"), and
               mean -/+ scipy.stats.t.ppf(0.975, n - 1)*sd/sqrt(n); cases with
               n = 0, 1, 2, ties and large offsets
  wilcoxon     scipy.stats.wilcoxon(d, zero_method="wilcox", correction=False,
               alternative="two-sided", method=M) with M = "exact" when no difference is zero,
               no two |d| are equal and n <= 50, else "asymptotic" (docs/studies.md §3 fixes
               the choice; scipy's own method="auto" would use a permutation test for n <= 13
               with ties or zeros); cases with ties, zeros, n = 1, n = 2, only zeros, and n'
               both sides of 50
  holm         statsmodels.stats.multitest.multipletests(p, method="holm")
  rankings     docs/studies.md §3 written out in numpy/scipy (rankdata(method="average") with
               missing values as +inf, shared p_best, best by mean rank / mean / name, paired
               differences, the Wilcoxon rule above, Holm via statsmodels); cases with failed
               runs, ties, n = 1, n = 2, an all-failed replicate, identical controllers
  seeds        SplitMix64 (mix, the generator, replicate seeds s_r = mix(seed + r)) and the
               draws of docs/studies.md §1 (uniform, normal by Box-Muller, loguniform, choice)
               computed here with Python integers masked to 64 bits

Usage (from the repository root):
  python3 -m venv /tmp/venv-study && /tmp/venv-study/bin/pip install numpy scipy statsmodels
  /tmp/venv-study/bin/python tools/study_reference.py
"""
import json
import math
import os
import sys

import numpy as np
import scipy
import statsmodels
from scipy import stats
from statsmodels.stats.multitest import multipletests

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "crates", "study", "tests", "fixtures", "study_reference.json")

MASK = (1 << 64) - 1
GOLDEN = 0x9E3779B97F4A7C15


def mix(x):
    z = (x + GOLDEN) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


class SplitMix64:
    def __init__(self, seed):
        self.state = seed & MASK

    def next_u64(self):
        out = mix(self.state)
        self.state = (self.state + GOLDEN) & MASK
        return out

    def next_f64(self):
        return (self.next_u64() >> 11) * (1.0 / (1 << 53))


def draw(dist, rng):
    kind = dist["dist"]
    if kind == "uniform":
        return dist["low"] + (dist["high"] - dist["low"]) * rng.next_f64()
    if kind == "normal":
        u1, u2 = rng.next_f64(), rng.next_f64()
        return dist["mean"] + dist["sd"] * math.sqrt(-2.0 * math.log(1.0 - u1)) * math.cos(
            2.0 * math.pi * u2
        )
    if kind == "loguniform":
        a, b = math.log(dist["low"]), math.log(dist["high"])
        return math.exp(a + (b - a) * rng.next_f64())
    if kind == "choice":
        v = dist["values"]
        return v[min(int(rng.next_f64() * len(v)), len(v) - 1)]
    raise ValueError(kind)


def num(x):
    """A float for JSON, None for NaN / absent."""
    if x is None:
        return None
    x = float(x)
    return None if math.isnan(x) else x


def summary(values):
    x = np.asarray(values, dtype=float)
    n = len(x)
    out = {"values": [float(v) for v in x], "n": n}
    if n == 0:
        out.update(mean=None, sd=None, median=None, p05=None, p95=None, ci95_low=None, ci95_high=None)
        return out
    mean = np.mean(x)
    med, p05, p95 = np.percentile(x, [50, 5, 95])
    out.update(mean=num(mean), median=num(med), p05=num(p05), p95=num(p95))
    if n < 2:
        out.update(sd=None, ci95_low=None, ci95_high=None)
        return out
    sd = np.std(x, ddof=1)
    # mean -/+ t sd/sqrt(n) written out: scipy's t.interval refuses scale = 0 (sd = 0 gives NaN)
    half = stats.t.ppf(0.975, n - 1) * (sd / math.sqrt(n))
    lo, hi = mean - half, mean + half
    out.update(sd=num(sd), ci95_low=num(lo), ci95_high=num(hi))
    return out


def wilcoxon_method(d):
    d = np.asarray(d, dtype=float)
    nz = d[d != 0]
    ties = len(np.unique(np.abs(nz))) < len(nz)
    return "exact" if (len(nz) == len(d) and not ties and len(d) <= 50) else "asymptotic"


def wilcoxon(d):
    d = np.asarray(d, dtype=float)
    nz = d[d != 0]
    if len(nz) == 0:
        return {"d": [float(v) for v in d], "p": None, "method": None, "w_plus": None, "n_nonzero": 0}
    method = wilcoxon_method(d)
    res = stats.wilcoxon(d, zero_method="wilcox", correction=False, alternative="two-sided", method=method)
    r = stats.rankdata(np.abs(nz))
    return {
        "d": [float(v) for v in d],
        "p": num(res.pvalue),
        "method": method,
        "w_plus": float(r[nz > 0].sum()),
        "n_nonzero": int(len(nz)),
    }


def holm(p):
    present = [i for i, v in enumerate(p) if v is not None]
    out = [None] * len(p)
    if present:
        adj = multipletests([p[i] for i in present], method="holm")[1]
        for i, a in zip(present, adj):
            out[i] = float(a)
    return out


def ranking(names, values):
    """values[c][r]: float or None (not ok / not finite)."""
    k, reps = len(names), len(values[0])
    big = np.array([[np.inf if v is None else v for v in row] for row in values])
    ranks = np.zeros((k, reps))
    credit = np.zeros((k, reps))
    for r in range(reps):
        ranks[:, r] = stats.rankdata(big[:, r], method="average")
        finite = np.isfinite(big[:, r])
        if finite.any():
            best = big[finite, r].min()
            hit = finite & (big[:, r] == best)
            credit[hit, r] = 1.0 / hit.sum()
    mean_rank = ranks.mean(axis=1)
    p_best = credit.mean(axis=1)
    mean_value = [np.mean(big[c][np.isfinite(big[c])]) if np.isfinite(big[c]).any() else np.inf for c in range(k)]
    best = sorted(range(k), key=lambda c: (mean_rank[c], mean_value[c], names[c]))[0]
    rows = []
    for c in range(k):
        row = {"mean_rank": float(mean_rank[c]), "p_best": float(p_best[c]), "is_best": c == best}
        if c == best:
            row.update(mean_diff_vs_best=0.0, diff_ci95_low=None, diff_ci95_high=None, wilcoxon_p=None)
        else:
            both = np.isfinite(big[c]) & np.isfinite(big[best])
            d = big[c][both] - big[best][both]
            s = summary(d)
            row.update(
                mean_diff_vs_best=s["mean"],
                diff_ci95_low=s["ci95_low"],
                diff_ci95_high=s["ci95_high"],
                wilcoxon_p=wilcoxon(d)["p"] if len(d) else None,
            )
        rows.append(row)
    adj = holm([r["wilcoxon_p"] for r in rows])
    for r, a in zip(rows, adj):
        r["wilcoxon_p_holm"] = a
    return {"names": names, "values": values, "rows": rows}


def main():
    rng = np.random.default_rng(20261217)

    t_cases = []
    for df in [1, 2, 3, 4, 5, 7, 10, 20, 29, 30, 49, 50, 99, 100, 249, 999, 1000, 1001, 2499, 9999, 1e5, 1e6]:
        t_cases.append({"p": 0.975, "df": float(df), "t": float(stats.t.ppf(0.975, df))})
    for df in [1, 3, 12, 60, 5000]:
        for p in [0.025, 0.6, 0.9, 0.995, 0.9999]:
            t_cases.append({"p": p, "df": float(df), "t": float(stats.t.ppf(p, df))})

    sums = [
        [],
        [2.5],
        [1.0, 3.0],
        [1.0, 2.0, 3.0, 4.0],
        [5.0, 5.0, 5.0],
        list(rng.normal(0.1, 0.02, 7)),
        list(np.round(rng.normal(1.0, 0.3, 100), 1)),  # many ties
        list(rng.lognormal(0.0, 1.0, 1000)),
        list(1e8 + rng.normal(0.0, 1e-3, 50)),  # large offset
        list(rng.normal(0.0, 1.0, 21)),
    ]
    summaries = [summary(v) for v in sums]

    wcases = [
        [0.3],
        [-0.3],
        [1.0, -2.0],
        [1.0, 2.0],
        [0.0, 1.0],
        [0.0, 0.0],
        [1.0, 1.0, -2.0, 3.0],
        [0.0, 0.0, 1.0, -1.0, 2.0, 3.0, 3.0],
        [0.0, 1.0, 2.0, 3.0, -4.0, 5.0, 6.0, 7.0, 8.0],
        list(rng.normal(0.01, 0.05, 12)),
        list(rng.normal(0.0, 1.0, 50)),  # exact, n = 50
        list(rng.normal(0.0, 1.0, 51)),  # asymptotic, n = 51
        list(np.round(rng.normal(0.2, 1.0, 50), 1)),  # n = 50 with ties: asymptotic
        list(np.round(rng.normal(0.1, 1.0, 60), 1)),  # zeros and ties, n = 60
        list(rng.normal(0.3, 1.0, 49)) + [0.0],  # n' = 49, one zero: asymptotic
        list(np.arange(1.0, 21.0)),  # all positive, n = 20: p = 2/2^20
        list(np.arange(1.0, 41.0) * 0.001),  # n = 40: p = 2/2^40
        list(rng.normal(0.05, 0.01, 300)),  # far tail
        list(rng.normal(0.0, 1.0, 200)),
        list(rng.normal(-0.1, 1.0, 13)),
    ]
    wil = [wilcoxon(d) for d in wcases]

    holms = [[0.01, 0.04, 0.03], [0.5], [], [0.02, 0.02, 0.5], [0.3, None, 0.6, 0.001], [0.9, 0.8, 0.7]]
    holm_cases = [{"p": p, "adjusted": holm(p)} for p in holms]

    def with_failures(m, frac):
        return [[None if rng.random() < frac else float(v) for v in row] for row in m]

    rankings = [
        ranking(["pid", "fopid", "fuzzy-pid", "fuzzy-fopidf"],
                with_failures(np.round(rng.normal([[1.0], [0.98], [0.97], [0.95]], 0.03, (4, 30)), 2), 0.05)),
        ranking(["pid", "fuzzy-fopidf"], [[0.5], [0.4]]),
        ranking(["pid", "fuzzy-fopidf"], [[0.5, 0.6], [0.4, 0.7]]),
        ranking(["a", "b", "c"], [list(rng.normal(1.0, 0.1, 60)), list(rng.normal(1.02, 0.1, 60)),
                                  list(rng.normal(1.1, 0.1, 60))]),
        ranking(["a", "b", "c"], [[1.0, None, 3.0], [2.0, None, 1.0], [2.0, None, None]]),
        ranking(["z", "y"], [[1.0, 2.0, 3.0], [1.0, 2.0, 3.0]]),
        ranking(["a", "never", "b"], [[1.0, 2.0], [None, None], [1.5, 1.0]]),
    ]

    seeds = {
        "mix": [{"x": str(x), "mix": str(mix(x))} for x in [0, 1, 2, 7, 42, 1 << 63, MASK]],
        "splitmix64_seed0": [str(v) for v in (lambda g: [g.next_u64() for _ in range(5)])(SplitMix64(0))],
        "uniform_seed0": (lambda g: [g.next_f64() for _ in range(5)])(SplitMix64(0)),
        "replicate_seeds": [
            {"seed": str(s), "seeds": [str(mix((s + r) & MASK)) for r in range(5)]} for s in [0, 7, MASK]
        ],
    }
    dists = [
        ("disturbances.mismatch.mass", {"dist": "uniform", "low": 0.9, "high": 1.1}),
        ("robot.initial.y", {"dist": "normal", "mean": 0.0, "sd": 0.02}),
        ("robot.slip_stiffness", {"dist": "loguniform", "low": 250.0, "high": 1000.0}),
        ("trajectory.v0", {"dist": "choice", "values": [0.3, 0.5]}),
    ]
    draws = []
    for r in range(10):
        s = mix((7 + r) & MASK)
        g = SplitMix64(s)
        draws.append({"replicate": r, "seed": str(s), "values": [draw(d, g) for _, d in dists]})
    seeds["draws"] = {"master_seed": 7, "keys": [[k, d] for k, d in dists], "replicates": draws}

    out = {
        "generated_by": "tools/study_reference.py",
        "versions": {"python": sys.version.split()[0], "numpy": np.__version__, "scipy": scipy.__version__,
                     "statsmodels": statsmodels.__version__},
        "t_quantiles": t_cases,
        "summaries": summaries,
        "wilcoxon": wil,
        "holm": holm_cases,
        "rankings": rankings,
        "seeds": seeds,
    }
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        json.dump(out, f, indent=1, allow_nan=False)
        f.write("\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
