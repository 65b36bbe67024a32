"""95 % confidence intervals of a mean and of a difference of means, without SciPy.

* one sample: mean +- t(0.975, n-1) s / sqrt(n) (Student);
* a difference b - a of paired samples (realization k of both cases is the same ice field,
  common random numbers): d_k = b_k - a_k over the realizations present in both,
  mean(d) +- t(0.975, n-1) s_d / sqrt(n);
* a difference of independent samples: Welch's interval, mean(b) - mean(a) +- t(0.975, nu)
  sqrt(s_a^2/n_a + s_b^2/n_b), nu by Welch-Satterthwaite
  (nu = (v_a + v_b)^2 / (v_a^2/(n_a-1) + v_b^2/(n_b-1)), v = s^2/n).

A difference is resolved when its interval excludes 0. Two measures of the smallest
difference this ensemble size resolves, both from the standard error `se` and the degrees of
freedom `nu` of the difference:

* `min_resolvable`: the interval's half-width t(0.975, nu) se, the minimum detectable
  difference at 95 % two-sided: a true difference this large is resolved half the time;
* `min_detectable_power80`: (t(0.975, nu) + t(0.80, nu)) se, the difference resolved with
  80 % power (Bloom 1995, Evaluation Review 19, 547: the usual approximation to the
  non-central t, exact as nu -> infinity), assuming the spread measured here is the true one.

With fewer than 2 values (paired: 2 pairs; Welch: 2 in each sample) there is no spread to
measure: the interval and both measures are NaN and the difference is not resolved.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def t_quantile(p: float, df: float) -> float:
    """Quantile of Student's t distribution (no SciPy): bisection on the CDF, the CDF by
    Simpson's rule on the density; good to ~1e-6 for df >= 1 (not necessarily whole),
    p in (0.5, 0.9999)."""
    if not df >= 1:
        return math.nan
    logc = math.lgamma((df + 1) / 2) - math.lgamma(df / 2) - 0.5 * math.log(df * math.pi)

    def cdf(x):
        # integrate in u = atan(s) so that heavy tails (df = 1) are smooth
        u = np.linspace(0.0, math.atan(x), 2001)
        s = np.tan(u)
        f = np.exp(logc - (df + 1) / 2 * np.log1p(s * s / df)) / np.cos(u) ** 2
        h = u[1] - u[0]
        return 0.5 + h / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum())

    lo, hi = 0.0, 1.0
    while cdf(hi) < p:
        hi *= 2.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if cdf(mid) < p else (lo, mid)
    return 0.5 * (lo + hi)


def _finite(values) -> np.ndarray:
    x = np.asarray(values, float).ravel()
    return x[np.isfinite(x)]


def ensemble_statistics(values) -> tuple[float, float, float, int]:
    """(mean, low, high, n) of the 95 % Student t interval over the finite values."""
    x = _finite(values)
    n = len(x)
    if n == 0:
        return math.nan, math.nan, math.nan, 0
    mean = float(x.mean())
    if n == 1:
        return mean, math.nan, math.nan, 1
    half = t_quantile(0.975, n - 1) * float(x.std(ddof=1)) / math.sqrt(n)
    return mean, mean - half, mean + half, n


@dataclass(frozen=True)
class Difference:
    """b - a with its 95 % interval (see the module docstring)."""

    mean: float
    low: float
    high: float
    resolved: bool
    min_resolvable: float          # interval half-width: 95 % two-sided minimum detectable difference
    min_detectable_power80: float  # difference resolved with 80 % power
    paired: bool
    n: int                         # pairs (paired), else the smaller sample's size
    dof: float                     # degrees of freedom of the t quantile (NaN: none)


def _difference(mean: float, se: float, dof: float, paired: bool, n: int) -> Difference:
    if not (math.isfinite(se) and dof >= 1):
        return Difference(mean, math.nan, math.nan, False, math.nan, math.nan, paired, n, math.nan)
    half = t_quantile(0.975, dof) * se
    low, high = mean - half, mean + half
    power = half + t_quantile(0.80, dof) * se
    return Difference(mean, low, high, bool(low > 0 or high < 0), half, power, paired, n, dof)


def paired_difference(a, b) -> Difference:
    """b - a over the pairs (a_k, b_k) where both are finite; `a`, `b` aligned by realization."""
    a, b = np.asarray(a, float).ravel(), np.asarray(b, float).ravel()
    d = (b - a)[np.isfinite(a) & np.isfinite(b)]
    n = len(d)
    mean = float(d.mean()) if n else math.nan
    se = float(d.std(ddof=1)) / math.sqrt(n) if n >= 2 else math.nan
    return _difference(mean, se, n - 1, True, n)


def welch_difference(a, b) -> Difference:
    """mean(b) - mean(a) of independent samples (their finite values), Welch's interval."""
    a, b = _finite(a), _finite(b)
    na, nb = len(a), len(b)
    mean = float(b.mean() - a.mean()) if na and nb else math.nan
    if na < 2 or nb < 2:
        return _difference(mean, math.nan, math.nan, False, min(na, nb))
    va, vb = a.var(ddof=1) / na, b.var(ddof=1) / nb
    se = math.sqrt(va + vb)
    denom = va**2 / (na - 1) + vb**2 / (nb - 1)
    # no spread in either sample: the interval is the point (any dof gives half-width 0)
    dof = (va + vb) ** 2 / denom if denom > 0 else float(na + nb - 2)
    return _difference(mean, se, float(dof), False, min(na, nb))
