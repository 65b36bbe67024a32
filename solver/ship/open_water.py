"""Open-water propeller characteristics K_T(J), K_Q(J): the Wageningen B-screw series.

K_T = sum C J^s (P/D)^t (A_E/A_0)^u Z^v over the 39 terms of Oosterveld & van Oossanen
(1975), K_Q likewise over 47 (data/wageningen_b_kt.csv, _kq.csv; at Re = 2e6, without the
series' Reynolds correction, which is fitted for 2e6 < Re < 2e9 only). J = u_P / (n D).
The MMG equations take a quadratic K_T(J); `quadratic_fit` gives it (and K_Q's) by least
squares over the working range of J.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

DATA = Path(__file__).with_name("data")


@cache
def _table(name: str) -> np.ndarray:
    """(n, 5) rows C, s, t, u, v (comment lines and the header skipped)."""
    return np.loadtxt(DATA / f"wageningen_b_{name}.csv", delimiter=",", comments="#",
                      ndmin=2)


def _poly(table: np.ndarray, j, pitch_ratio, area_ratio, blades):
    j = np.asarray(j, float)[..., None]
    c, s, t, u, v = table.T
    return np.sum(c * j ** s * pitch_ratio ** t * area_ratio ** u * blades ** v, axis=-1)


@dataclass(frozen=True)
class WageningenB:
    pitch_ratio: float = 0.8          # P/D
    area_ratio: float = 0.55          # expanded blade area A_E/A_0
    blades: int = 4

    def kt(self, j):
        return _poly(_table("kt"), j, self.pitch_ratio, self.area_ratio, self.blades)

    def kq(self, j):
        return _poly(_table("kq"), j, self.pitch_ratio, self.area_ratio, self.blades)

    def efficiency(self, j):
        j = np.asarray(j, float)
        return j * self.kt(j) / (2.0 * np.pi * self.kq(j))

    def quadratic_fit(self, j_max: float = 0.7, n: int = 71):
        """(k0, k1, k2) of K_T and (q0, q1, q2) of K_Q, least squares on 0 <= J <= j_max."""
        j = np.linspace(0.0, j_max, n)
        kt = np.polynomial.polynomial.polyfit(j, self.kt(j), 2)
        kq = np.polynomial.polynomial.polyfit(j, self.kq(j), 2)
        return tuple(map(float, kt)), tuple(map(float, kq))
