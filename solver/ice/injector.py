"""The injector: fills a region with non-overlapping floes of one shape to a target cover.

Concentration is the floes' top area inside the region over the region's area, the
ice-free patch counted as part of the region (as in the reference study). Floes are
kept wholly inside the region, so that area is simply N a for N floes of area a, and
N = round(c A / a) puts the achieved cover within a / (2 A) of the target c.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import CaseError
from .packing import FloeSet, PackingError, lattice_sites, place_random, relax, shape_lattice
from .regions import Rect, check_patch, check_region, patch_rect, region_rect
from .shapes import FloeShape, regular_shape

# Highest cover offered to random sequential addition, per shape. RSA jams at 54.7 % for
# disks (Feder 1980) and about 52-53 % for randomly oriented squares (Viot, Tarjus, Ricci &
# Talbot 1992, J. Chem. Phys. 97, 5212); the number of tries grows steeply well before
# that, so we stop some way short. `benchmarks/inject_throughput.py` measures the cost.
RANDOM_COVER_LIMIT = {"circle": 0.45, "square": 0.40, "triangle": 0.35, "polygon": 0.40}
# The concentration must be settable to within 0.5 points: a / A <= 2 * 0.005.
MAX_COVER_STEP = 0.01
# Floes start at least this fraction of their circumradius apart (never touching).
CLEARANCE_FRACTION = 1e-4
# Most floes a field may have: 1e6 is the largest field the DEM was measured at (about
# 3e9 floe-steps/s on an H100, docs in ARCHITECTURE.md), 30 times the reference study's
# largest (V1, 29 722 floes); above it a field would run for hours, or days on a CPU.
MAX_FLOES = 1_000_000


@dataclass
class IceField:
    """A generated floe field (SI units; orientation in radians)."""

    shape: FloeShape
    x_m: np.ndarray
    y_m: np.ndarray
    theta_rad: np.ndarray
    thickness_m: float
    density_kg_m3: float
    region: Rect
    patch: Rect | None
    target_concentration: float
    seed: int
    packing: dict = field(default_factory=dict)

    @property
    def n_floes(self) -> int:
        return len(self.x_m)

    @property
    def achieved_concentration(self) -> float:
        return self.n_floes * self.shape.area_m2 / self.region.area_m2


def field_seed(ice: dict, realization: int) -> int:
    """Seed from the ice parameters and the realization index alone.

    SHA-256 of the canonical JSON of the (defaults-filled) ice section and the index, so
    cases that differ only in the ship, contact or manoeuvre share one field.
    """
    text = json.dumps({"ice": ice, "realization": realization}, sort_keys=True,
                      separators=(",", ":"))
    # 63 bits, so the seed fits a signed 64-bit NetCDF attribute.
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "little") >> 1


def floe_shape(ice: dict) -> FloeShape:
    """The floe shape of a validated ice section, with size errors named by key."""
    size_keys = [k for k in ("side_m", "diameter_m", "area_m2") if ice.get(k) is not None]
    if len(size_keys) != 1:
        raise CaseError("ice", "give exactly one floe size: side_m, diameter_m or area_m2 "
                        f"(got {', '.join(size_keys) or 'none'})")
    kind = ice["shape"]
    if kind == "polygon" and ice.get("n_sides") is None:
        raise CaseError("ice.n_sides", "required for shape polygon; allowed range 3 to 12")
    if kind != "polygon" and ice.get("n_sides") is not None:
        raise CaseError("ice.n_sides", f"only for shape polygon (shape is {kind})")
    if kind == "circle" and size_keys == ["side_m"]:
        raise CaseError("ice.side_m", "a circle has no side; give diameter_m or area_m2")
    if kind != "circle" and size_keys == ["diameter_m"]:
        raise CaseError("ice.diameter_m", f"a {kind} has no diameter; give side_m or area_m2")
    key = size_keys[0]
    return regular_shape(kind, ice.get("n_sides"), **{key: ice[key]})


def _check_fits(ice: dict, shape: FloeShape, region: Rect) -> None:
    narrow = min(region.width_x, region.width_y)
    if 2.0 * shape.circumradius_m > narrow:
        key = next(k for k in ("side_m", "diameter_m", "area_m2") if ice.get(k) is not None)
        ratio = narrow / (2.0 * shape.circumradius_m)
        largest = ice[key] * (ratio * ratio if key == "area_m2" else ratio)
        raise CaseError(f"ice.{key}", f"{ice[key]:g}: floes larger than the region "
                        f"({narrow:g} m across); allowed range 0 to {largest:.6g}")


def _patch_area(region: Rect, patch: Rect | None) -> float:
    cut = patch.intersection(region) if patch is not None else None
    return cut.area_m2 if cut is not None else 0.0


def _densest_scale(lattice, clearance_m: float) -> float:
    """The smallest lattice scale: neighbours kept 4 clearances apart (room for the jitter)."""
    return 1.0 + 4.0 * clearance_m / lattice.neighbour_m


def _floe_count(concentration: float, region: Rect, shape: FloeShape) -> int:
    """The field's floe count N = round(c A / a), the region's A and the floe's a."""
    return round(concentration * region.area_m2 / shape.area_m2)


def _clearance_m(shape: FloeShape) -> float:
    """The gap kept between floes (m): CLEARANCE_FRACTION of the circumradius."""
    return CLEARANCE_FRACTION * shape.circumradius_m


def _lattice_offset(rng, lattice) -> tuple[float, float]:
    """The lattice's offset: the field's first random draw."""
    return tuple(rng.uniform(0.0, 1.0, 2) * lattice.neighbour_m)


def _find_lattice(floes: FloeSet, n_target: int, theta0: float, rng, ice: dict):
    """Largest lattice scale with at least n_target sites; raises CaseError when none."""
    lattice = shape_lattice(floes.shape)
    offset = _lattice_offset(rng, lattice)
    free_area = floes.region.area_m2 - _patch_area(floes.region, floes.patch)
    scale_min = _densest_scale(lattice, floes.clearance_m)
    scale = max(scale_min, math.sqrt(lattice.cover(floes.shape.area_m2) * free_area /
                                     (max(n_target, 1) * floes.shape.area_m2)))
    while True:
        sites = lattice_sites(floes, lattice, scale, theta0, offset)
        if len(sites[0]) >= n_target:
            return lattice, scale, sites
        if scale <= scale_min:
            reach = len(sites[0]) * floes.shape.area_m2 / floes.region.area_m2
            raise CaseError("ice.concentration", f"{ice['concentration']:g} is above what "
                            f"lattice packing of {floes.shape.kind}s reaches in this region; "
                            f"allowed range 0.01 to {math.floor(reach * 1e4) / 1e4:g}")
        scale = max(scale_min, scale * 0.998)


def _most_sites(shape: FloeShape, lattice, scale: float, region: Rect, theta0: float) -> int:
    """At most how many sites of the lattice (turned by theta0, scaled by `scale` or more)
    hold a floe wholly inside the region, whatever the lattice's offset: the packing's sites
    (lattice_sites) can be no more. For each basis point the centres of whole floes lie in
    the region less the floe's extents there, a W x H rectangle. The lattice is a set of
    rows along any of its primitive vectors a: rows h = cell / |a| apart, of which at most
    floor(w / h) + 1 meet the rectangle (w its width across a), each holding at most
    floor(L / |a|) + 1 sites on the longest chord L along a; the least over a = a1, a2,
    a1 + a2, a1 - a2."""
    c, s = math.cos(theta0), math.sin(theta0)
    a1, a2 = (scale * np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]]) for v in (lattice.a1, lattice.a2))
    cell = abs(a1[0] * a2[1] - a1[1] * a2[0])
    total = 0
    for _, _, dtheta in lattice.basis:
        outline = shape.outline(0.0, 0.0, theta0 + dtheta)
        w_x = region.width_x - float(np.ptp(outline[..., 0]))
        w_y = region.width_y - float(np.ptp(outline[..., 1]))
        if w_x < 0.0 or w_y < 0.0:
            continue
        best = math.inf
        for a in (a1, a2, a1 + a2, a1 - a2):
            length = float(np.hypot(*a))
            ux, uy = abs(a[0]) / length, abs(a[1]) / length
            chord = min(w_x / ux if ux > 0 else math.inf, w_y / uy if uy > 0 else math.inf)
            across = w_x * uy + w_y * ux
            # 1e-9: a ratio that is whole in exact arithmetic must not round down
            rows = math.floor(across * length / cell + 1e-9) + 1
            best = min(best, rows * (math.floor(chord / length + 1e-9) + 1))
        total += best
    return total


def check_ice(ice: dict) -> tuple[FloeShape, Rect, Rect | None, str]:
    """Checks that need no packing: shape and size, region, fit, cover granularity, the
    floe count (MAX_FLOES), the random-placement limit and the densest lattice's cover.
    Returns the shape, region, patch and the packing method."""
    shape = floe_shape(ice)
    check_region(ice["region"])
    check_patch(ice.get("ice_free_patch"))
    region = region_rect(ice["region"])
    patch = patch_rect(ice.get("ice_free_patch"))
    _check_fits(ice, shape, region)
    target = ice["concentration"]
    n_floes = _floe_count(target, region, shape)
    if n_floes > MAX_FLOES:
        most = MAX_FLOES * shape.area_m2 / region.area_m2
        raise CaseError("ice.concentration", f"{target:g} makes {n_floes} floes in this region, "
                        f"more than the {MAX_FLOES} a field may have; allowed range 0.01 to "
                        f"{most:.4g} (or larger floes, or a smaller region)")
    if shape.area_m2 / region.area_m2 > MAX_COVER_STEP:
        need = shape.area_m2 / MAX_COVER_STEP
        raise CaseError("ice.region", f"area {region.area_m2:g} m2 is too small to set the "
                        f"concentration of {shape.area_m2:g} m2 floes within 0.5 points; "
                        f"allowed range {need:.6g} m2 and up")
    # Random placement fills only the part outside the patch, so its cover there is higher.
    free = 1.0 - _patch_area(region, patch) / region.area_m2
    limit = RANDOM_COVER_LIMIT[shape.kind] * free
    method = ice["packing"]["method"]
    if method == "auto":
        method = "random" if target <= limit else "lattice"
    if method == "random" and target > limit:
        raise CaseError("ice.concentration", f"{target:g} is above what random placement of "
                        f"{shape.kind}s reaches here; allowed range 0.01 to {limit:.4g} "
                        "(ice.packing.method: lattice packs denser)")
    if method == "lattice":
        # Two upper bounds on what the packing reaches, the smaller taken: the densest
        # lattice's cover of the free area, and the whole floes its rows can hold (the
        # floes cut by the region's edges are lost; _most_sites).
        lattice = shape_lattice(shape)
        scale = _densest_scale(lattice, _clearance_m(shape))
        reach = lattice.cover(shape.area_m2) / scale ** 2 * free
        most = _most_sites(shape, lattice, scale, region, math.radians(ice["orientation_deg"]))
        if target > reach or n_floes > most:
            reach = min(reach, most * shape.area_m2 / region.area_m2)
            raise CaseError("ice.concentration", f"{target:g} is above what lattice packing of "
                            f"{shape.kind}s can reach here (whole floes of the densest lattice "
                            "in the region, less the ice-free patch); allowed range 0.01 to "
                            f"{math.floor(reach * 1e4) / 1e4:g}")
    return shape, region, patch, method


def check_seeded_lattice(ice: dict, realization: int) -> None:
    """A lattice field's own lattice (the offset its seed draws) holds the target's floes at
    the densest scale: one site count, no packing. check_ice bounds every offset at once;
    the seeded one may hold fewer (e.g. 0.9003 of a 2 m x 1.5 m channel where the bound
    allows 0.9769), which only the inject job would find otherwise."""
    shape, region, patch, method = check_ice(ice)
    if method != "lattice":
        return
    n_target = _floe_count(ice["concentration"], region, shape)
    floes = FloeSet(shape, region, patch, _clearance_m(shape), capacity=1)
    lattice = shape_lattice(shape)
    offset = _lattice_offset(np.random.default_rng(field_seed(ice, realization)), lattice)
    scale = _densest_scale(lattice, floes.clearance_m)
    sites = len(lattice_sites(floes, lattice, scale, math.radians(ice["orientation_deg"]), offset)[0])
    if sites < n_target:
        reach = sites * shape.area_m2 / region.area_m2
        raise CaseError("ice.concentration", f"{ice['concentration']:g} is above what lattice "
                        f"packing of {shape.kind}s reaches in this region with realization "
                        f"{realization}'s lattice; allowed range 0.01 to "
                        f"{math.floor(reach * 1e4) / 1e4:g}")


def inject(ice: dict, realization: int = 0) -> IceField:
    """Generate the floe field of a validated, defaults-filled `ice` case section."""
    shape, region, patch, method = check_ice(ice)
    target = ice["concentration"]
    n_target = _floe_count(target, region, shape)
    packing = ice["packing"]
    seed = field_seed(ice, realization)
    rng = np.random.default_rng(seed)
    theta0 = math.radians(ice["orientation_deg"])
    spread = math.radians(ice["orientation_spread_deg"])
    clearance = _clearance_m(shape)
    floes = FloeSet(shape, region, patch, clearance, capacity=n_target)
    info = {"method": method}
    if method == "random":
        try:
            info["tries"] = place_random(floes, n_target, rng, theta0, spread)
        except PackingError as err:
            raise CaseError("ice.concentration", f"{target:g}: {err}; allowed range 0.01 to "
                            f"{floes.n * shape.area_m2 / region.area_m2:.4f} with this seed "
                            "(ice.packing.method: lattice packs denser)") from None
    else:
        lattice, scale, (xs, ys, ts) = _find_lattice(floes, n_target, theta0, rng, ice)
        keep = np.sort(rng.choice(len(xs), n_target, replace=False))
        for x, y, t in zip(xs[keep], ys[keep], ts[keep]):
            if not floes.admissible(x, y, t):
                raise AssertionError("lattice site overlaps: packing bug")
            floes.add(x, y, t)
        gap = (scale - 1.0) * lattice.neighbour_m
        step_m = packing["jitter"] * gap
        info.update(lattice_scale=scale, lattice_sites=len(xs), relax_sweeps=packing["relax_sweeps"],
                    relax_step_m=step_m)
        info["relax_acceptance"] = relax(floes, packing["relax_sweeps"], step_m, rng,
                                         floes.theta[: floes.n].copy(), spread)
    x, y, theta = floes.arrays()
    info["clearance_m"] = clearance
    return IceField(shape=shape, x_m=x, y_m=y, theta_rad=theta, thickness_m=ice["thickness_m"],
                    density_kg_m3=ice["density_kg_m3"], region=region, patch=patch,
                    target_concentration=target, seed=seed, packing=info)
