"""A parametric ice-going hull from the principal dimensions, as a closed triangle mesh.

The reference study's hull lines are not published; this hull has its dimensions (Lpp,
B, T, displacement) and an ice-going bow without a protruding bulb. Body frame: x forward
from the aft perpendicular (AP), y to port, z up from the keel.

Half-breadth y(u, z) on a grid of waterlines z and a longitudinal parameter u in [0, 1]:

* Sections: y = B/2 s(z) b(x, z), with s(z) = (1 - (1 - z/T)^p)^(1/p) below the waterline
  (a full U section whose bilge tightens as p grows) and s = 1 above it.
* Bow: a straight raked stem at `stem_angle_deg` to the waterline (the Finnish-Swedish
  rules' phi_1), x_stem(z) = FP + (z - T) / tan(phi_1), and waterlines
  b = 1 - (1 - xi)^q over the bow length, xi = (x_stem - x) / L_bow, with q set so that the
  waterline angle at B/4 is `waterline_angle_deg` (the rules' alpha).
* Stern: waterlines b = 1 - (1 - xi_r)^q_r over the run L_run to a transom of half-width
  `transom_fraction` B/2 at x = Lpp - Lwl (the waterline's aft end).
* Parallel midbody in between; its length is solved so that the volume below T equals the
  target displacement (the block coefficient follows).

Above the waterline the bow flares: the stem keeps its rake up to the deck at depth D, and
sections keep their waterline breadth (wall-sided), which gives the flare angle psi of the
rules from alpha and phi (tan psi = tan phi / sin alpha).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import CaseError
from .hydrostatics import Hydrostatics, hydrostatics


@dataclass
class HullForm:
    lpp_m: float = 7.571
    lwl_m: float = 7.686
    beam_m: float = 1.093
    draught_m: float = 0.451
    depth_m: float = 0.70                 # keel to deck (freeboard 0.25 m, 7.4 m full scale)
    displacement_m3: float = 3.222
    # Chosen (see docs): a raked stem of 60 deg (an "invisible" bulb leaves the stem
    # nearly upright; 1A merchant bows lie between 30 and 90 deg), a waterline angle of
    # 30 deg at B/4 and a short bow and run, which with the solved midbody give the
    # study's displacement (Cb 0.85 on Lwl), a wetted surface within 0.3 % of 13.806 m^2
    # and an LCB 0.03 m aft of the study's LCG.
    stem_angle_deg: float = 60.0          # phi_1
    waterline_angle_deg: float = 30.0     # alpha at B/4
    bow_length_fraction: float = 0.15     # L_bow / Lpp
    run_length_fraction: float = 0.18     # L_run / Lpp
    transom_fraction: float = 0.40
    section_exponent: float = 12.0        # p: bilge fullness
    stern_exponent: float = 3.0           # q_r
    n_u: int = 121
    n_z: int = 41
    midbody_fraction: float = field(default=0.0, init=False)  # set by solving the displacement

    # --- geometry
    @property
    def x_aft(self) -> float:
        return self.lpp_m - self.lwl_m

    def stem_x(self, z):
        return self.lpp_m + (np.asarray(z) - self.draught_m) / math.tan(math.radians(self.stem_angle_deg))

    def bow_exponent(self) -> float:
        """q with a waterline angle alpha where y = B/4: (B/2) q 0.5^((q-1)/q) / L_bow = tan alpha."""
        target = math.tan(math.radians(self.waterline_angle_deg)) * self.bow_length_fraction \
            * self.lpp_m / (0.5 * self.beam_m)
        if target < 1.0:
            # q = 1 is the straight wedge from the stem to B/2, the finest this family has
            finest = math.degrees(math.atan(0.5 * self.beam_m / (self.bow_length_fraction * self.lpp_m)))
            raise CaseError("ship.waterline_angle_deg",
                            f"{self.waterline_angle_deg:g} is finer than this hull's bow allows: "
                            f"allowed {finest:.1f} to 60 deg (a straight waterline from the stem)")
        lo, hi = 1.0 + 1e-9, 20.0
        for _ in range(80):
            q = 0.5 * (lo + hi)
            lo, hi = (q, hi) if q * 0.5 ** ((q - 1) / q) < target else (lo, q)
        return 0.5 * (lo + hi)

    def section(self, z):
        z = np.asarray(z, float)
        t = np.clip(z / self.draught_m, 0.0, 1.0)
        p = self.section_exponent
        return np.where(z >= self.draught_m, 1.0, (1.0 - (1.0 - t) ** p) ** (1.0 / p))

    def half_breadth(self, x, z, midbody_fraction: float | None = None):
        """y(x, z) >= 0 (m); zero ahead of the stem and aft of the transom."""
        x, z = np.broadcast_arrays(np.asarray(x, float), np.asarray(z, float))
        mid = self.midbody_fraction if midbody_fraction is None else midbody_fraction
        l_bow = self.bow_length_fraction * self.lpp_m
        l_run = self.run_length_fraction * self.lpp_m
        x_stem = self.stem_x(z)
        x_pf = self.lpp_m - l_bow                      # forward end of the midbody (at T)
        x_pa = x_pf - mid * self.lpp_m                 # aft end of the midbody
        x_tr = x_pa - l_run                            # where the run reaches the transom
        b = np.ones_like(x)
        xi = np.clip((x_stem - x) / l_bow, 0.0, 1.0)
        bow = x > x_pf - (x_stem - self.lpp_m)
        b = np.where(bow, 1.0 - (1.0 - xi) ** self.bow_exponent(), b)
        xi_r = np.clip((x - x_tr) / l_run, 0.0, 1.0)
        tr = self.transom_fraction
        run = x < x_pa
        b = np.where(run, tr + (1.0 - tr) * (1.0 - (1.0 - xi_r) ** self.stern_exponent), b)
        b = np.where((x > x_stem) | (x < self.x_aft), 0.0, b)
        return 0.5 * self.beam_m * self.section(z) * b

    # --- mesh
    def mesh(self, midbody_fraction: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Closed, outward-oriented mesh: both sides, the transom, and the deck."""
        zs = waterline_levels(self.depth_m, self.draught_m, self.n_z)
        us = np.linspace(0.0, 1.0, self.n_u)
        rows = []
        for z in zs:
            x = self.x_aft + us * (self.stem_x(z) - self.x_aft)
            x[-1] = self.stem_x(z)
            y = self.half_breadth(x, np.full_like(x, z), midbody_fraction)
            y[-1] = 0.0
            rows.append(np.column_stack([x, y, np.full_like(x, z)]))
        grid = np.array(rows)                           # (nz, nu, 3), port side
        return grid_mesh(grid, grid * np.array([1.0, -1.0, 1.0]))

    def solve_displacement(self) -> HullForm:
        """Set the midbody length so the volume below T is the target displacement. The
        volume is linear in the midbody length (a prism of the midship section), so the
        secant method lands in a few steps; it stops at 1e-12 relative."""
        def volume(mid):
            v, t = self.mesh(mid)
            return hydrostatics(v, t, self.draught_m).volume_m3 - self.displacement_m3

        a, b = 0.0, 1.0 - self.bow_length_fraction - self.run_length_fraction
        fa, fb = volume(a), volume(b)
        for _ in range(20):
            mid = b - fb * (b - a) / (fb - fa)
            fm = volume(mid)
            a, fa, b, fb = b, fb, mid, fm
            if abs(fm) < 1e-12 * self.displacement_m3:
                break
        self.midbody_fraction = b
        return self

    def hydrostatics(self) -> Hydrostatics:
        v, t = self.mesh()
        return hydrostatics(v, t, self.draught_m)


def waterline_levels(depth_m: float, draught_m: float, n_z: int) -> np.ndarray:
    """Heights above the keel (m) of the hull grid's waterlines: n_z from the keel to the
    deck, cosine-spaced (fine near the keel, where the bilge turns), and the draught."""
    zs = depth_m * (1.0 - np.cos(np.linspace(0.0, math.pi / 2, n_z)))
    return np.unique(np.concatenate([zs, [draught_m]]))


def grid_mesh(port: np.ndarray, stbd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The outward mesh of a hull grid: port and starboard points (waterlines, stations, 3),
    waterlines from the keel up and stations from aft forward; quads between neighbours on
    each side, closed by the transom (first station), the keel seam (first waterline), the
    stem seam (last station) and the deck (last waterline)."""
    nz, nu = port.shape[:2]
    vertices = np.vstack([port.reshape(-1, 3), stbd.reshape(-1, 3)])
    off = nz * nu

    def idx(j, i, side=0):
        return side * off + j * nu + i

    tris = []
    for j in range(nz - 1):
        for i in range(nu - 1):
            a, b, c, d = idx(j, i), idx(j, i + 1), idx(j + 1, i + 1), idx(j + 1, i)
            tris += [[a, b, c], [a, c, d]]          # port: normal towards +y
            a, b, c, d = (idx(j, i, 1), idx(j, i + 1, 1), idx(j + 1, i + 1, 1), idx(j + 1, i, 1))
            tris += [[a, c, b], [a, d, c]]          # starboard: mirrored
    for j in range(nz - 1):                         # transom (i = 0), facing aft
        a, b, c, d = idx(j, 0), idx(j + 1, 0), idx(j + 1, 0, 1), idx(j, 0, 1)
        tris += [[a, b, c], [a, c, d]]
    for i in range(nu - 1):                         # bottom seam is closed by y = 0 at z = 0
        a, b, c, d = idx(0, i), idx(0, i + 1), idx(0, i + 1, 1), idx(0, i, 1)
        tris += [[a, c, b], [a, d, c]]
    last = nu - 1
    for j in range(nz - 1):                         # stem seam (y = 0 on both sides)
        a, b, c, d = idx(j, last), idx(j + 1, last), idx(j + 1, last, 1), idx(j, last, 1)
        tris += [[a, c, b], [a, d, c]]
    for i in range(nu - 1):                         # deck (j = nz - 1), facing up
        a, b, c, d = idx(nz - 1, i), idx(nz - 1, i + 1), idx(nz - 1, i + 1, 1), idx(nz - 1, i, 1)
        tris += [[a, b, c], [a, c, d]]
    # The quads above are wound clockwise seen from outside; turn them all outward.
    return vertices, np.array(tris, dtype=np.int32)[:, ::-1].copy()
