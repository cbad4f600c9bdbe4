#!/usr/bin/env python3
"""Reference values for the exact permutation p-value of the signed-rank statistic with ties
and zeros (docs/studies.md §3, "When the report calls a difference supported").

Writes crates/results/tests/fixtures/signed_rank_exact.json, which
crates/results/tests/signed_rank_exact.rs compares with (the Rust tests never run Python):

  cases   per list of paired differences d (n' <= 20 non-zero):
            p_permutation  (n' >= 2, scipy's least) scipy.stats.permutation_test((d',), W+, permutation_type="samples",
                           n_resamples=inf, alternative="two-sided"): d' the non-zero d, W+ the
                           sum of the midranks (rankdata(|d'|), method "average") of the
                           positive d'; with one sample scipy flips the sign of each
                           observation, all 2^n' patterns
            p_enumerated   the same by enumerating the 2^n' sign patterns here with exact
                           fractions: #{|W+ - E| >= |w - E|} / 2^n', E = n'(n'+1)/4 (the script
                           stops if the two disagree by more than 1e-12); extreme_patterns
                           is the count itself, an integer that JSON carries exactly
            p_scipy_exact  scipy.stats.wilcoxon(d, method="exact") where it applies (no zero,
                           no tie)
            p_asymptotic   scipy.stats.wilcoxon(d, zero_method="wilcox", correction=False,
                           method="asymptotic"), what the tables carry with ties or zeros
          cases with all differences tied, ties and zeros, n' = 1 ... 20, both signs

Usage (from the repository root):
  python3 -m venv /tmp/venv-stats && /tmp/venv-stats/bin/pip install scipy
  /tmp/venv-stats/bin/python tools/signed_rank_reference.py
"""
import json
import os
import sys
from fractions import Fraction

import numpy as np
import scipy
from scipy import stats

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "crates", "results", "tests", "fixtures", "signed_rank_exact.json")


def w_plus(x, axis=-1):
    """The sum of the midranks of |x| over the positive x, along `axis`."""
    x = np.asarray(x)
    ranks = stats.rankdata(np.abs(x), method="average", axis=axis)
    return np.sum(np.where(x > 0, ranks, 0.0), axis=axis)


def p_permutation(nz):
    res = stats.permutation_test(
        (np.asarray(nz),),
        w_plus,
        permutation_type="samples",
        vectorized=True,
        n_resamples=np.inf,
        alternative="two-sided",
        batch=1 << 14,
    )
    return float(res.pvalue)


def p_enumerated(nz):
    """Every sign pattern, in integers: twice the midranks, twice W+ and n'(n'+1) = 4E."""
    ranks = [Fraction(r).limit_denominator(2) for r in stats.rankdata(np.abs(nz), method="average")]
    doubled = np.array([int(2 * r) for r in ranks], dtype=np.int64)
    n = len(nz)
    w2 = int(sum(r for r, x in zip(doubled, nz) if x > 0))
    total = n * (n + 1)
    patterns = (np.arange(2**n, dtype=np.int64)[:, None] >> np.arange(n)) & 1
    s2 = patterns @ doubled
    hits = int(np.count_nonzero(np.abs(2 * s2 - total) >= abs(2 * w2 - total)))
    return hits


def case(d):
    d = [float(x) for x in d]
    nz = [x for x in d if x != 0.0]
    assert 1 <= len(nz) <= 20, d
    # scipy's permutation_test needs two observations
    perm = p_permutation(nz) if len(nz) >= 2 else None
    hits = p_enumerated(nz)
    enum = float(Fraction(hits, 2 ** len(nz)))
    if perm is not None and abs(perm - enum) > 1e-12:
        sys.exit(f"permutation_test {perm} and the enumeration {enum} disagree on {d}")
    absd = np.abs(nz)
    untied = len(nz) == len(d) and len(np.unique(absd)) == len(absd)
    exact = (
        float(stats.wilcoxon(d, zero_method="wilcox", correction=False, method="exact").pvalue)
        if untied
        else None
    )
    asym = float(
        stats.wilcoxon(d, zero_method="wilcox", correction=False, method="asymptotic").pvalue
    )
    return {
        "d": d,
        "n_nonzero": len(nz),
        "p_permutation": perm,
        "extreme_patterns": hits,
        "p_enumerated": enum,
        "p_scipy_exact": exact,
        "p_asymptotic": asym,
    }


def main():
    rng = np.random.default_rng(20260425)
    cases = [
        [0.5] * 4,  # the new user's study: all tied, scipy's approximation says 0.046
        [-0.5] * 4,
        [0.5] * 5,
        [0.5] * 6,
        [0.25] * 10,
        [1.0] * 20,
        [0.0, 1.0, 1.0, 1.0],
        [1.0, -1.0, 2.0],
        [0.3],
        [0.0, -0.3],
        [1.0, 2.0],
        [1.0, 1.0, -2.0, 3.0],
        [0.0, 0.0, 1.0, -1.0, 2.0, 3.0, 3.0],
        [0.0, 1.0, 2.0, 3.0, -4.0, 5.0, 6.0, 7.0, 8.0],
        [2.0, 2.0, 2.0, -2.0, 2.0, 2.0, 2.0, 2.0],
        [1.0, 2.0, 3.0, 4.0, 5.0, 6.0],  # untied: scipy's exact too
        list(np.arange(1.0, 21.0)),
        [x * (-1) ** k for k, x in enumerate(np.arange(1.0, 16.0))],
    ]
    # rounded normals: ties and zeros, n = 3 ... 20
    for n in range(3, 21):
        cases.append(list(np.round(rng.normal(0.3, 1.0, n), 0)))
        cases.append(list(np.round(rng.normal(0.0, 1.0, n), 1)))
    # untied random ones
    for n in [7, 12, 19]:
        cases.append(list(rng.normal(0.2, 1.0, n)))
    cases = [c for c in cases if any(x != 0.0 for x in c)]
    out = {
        "generated_by": "tools/signed_rank_reference.py",
        "versions": {"python": sys.version.split()[0], "numpy": np.__version__, "scipy": scipy.__version__},
        "cases": [case(d) for d in cases],
    }
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        json.dump(out, f, indent=1, allow_nan=False)
        f.write("\n")
    print(f"wrote {OUT} ({len(out['cases'])} cases)")


if __name__ == "__main__":
    main()
