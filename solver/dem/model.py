"""What a floe DEM run does not change: the floes' static properties, the contact law and the
water, and the time step and rest thresholds that follow from them (Newton's `Model`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import warp as wp

from ..constants import GRAVITY_M_S2
from ..errors import CaseError
from . import calibration
from .constants import choose_atomics
from .contact_law import ContactLaw
from .geometry import MAX_SIDES
from .water import Water

# Culling thresholds: a floe is at rest below this speed (m/s) and in equilibrium when its
# net force is below this fraction of its weight.
REST_SPEED_M_S = 1e-6
REST_FORCE_FRACTION = 1e-9
# The widths form drag acts on (see water.add_column).
FORM_DRAG_WIDTHS = ("projected", "circumradius")
# The surfaces the floes float on (see water.add_column and solver.flow.surface).
FREE_SURFACES = ("flat", "double_body")


@dataclass
class ContactSettings:
    """Contact constants in SI units (see `calibration` for the formulas)."""

    model: str = "linear"                 # linear | hertz
    stiffness_from: str = "spring"        # spring | modulus
    normal_stiffness_n_m: float = 1000.0
    youngs_modulus_pa: float = 290e6
    poisson_ratio: float = 0.3
    restitution: float = 0.3
    friction_ice_ice: float = 0.1
    friction_ice_body: float = 0.1
    hull_edge_contact: bool = False       # floe edges against the hull's sharp edges (edge_contact)

    @classmethod
    def from_case(cls, contact: dict) -> ContactSettings:
        return cls(model=contact["model"], stiffness_from=contact["stiffness_from"],
                   normal_stiffness_n_m=contact["normal_stiffness_N_m"],
                   youngs_modulus_pa=contact["youngs_modulus_MPa"] * 1e6,
                   poisson_ratio=contact["poisson_ratio"], restitution=contact["restitution"],
                   friction_ice_ice=contact["friction_ice_ice"],
                   friction_ice_body=contact["friction_ice_hull"],
                   hull_edge_contact=contact.get("hull_edge_contact", False))


@dataclass
class WaterSettings:
    """The water felt by the floes: density (kg/m3) and drag coefficients; a case's `water`
    section has exactly these keys."""

    density_kg_m3: float = 997.0
    form_drag: float = 1.0
    skin_drag: float = 0.0055
    heave_drag: float = 1.0
    floe_heave_added_mass: bool = True    # a33 = (4/3) rho_w a_eq^3 (see `calibration.heave_added_mass`)
    form_drag_width: str = "projected"    # projected | circumradius (the old 2 R)
    free_surface: str = "flat"            # flat (z = 0) | double_body (the hull flow's zeta)


def prism_inertia(mass, n_sides, radius, thickness):
    """Principal moments (Ixx, Iyy, Izz) of regular prisms about their centroid.

    Polar moment of a regular n-gon of circumradius R: m R^2 (1 + 2 cos^2(pi/n)) / 6
    (m R^2 / 2 for a circle); Ixx = Iyy = Izz / 2 + m h^2 / 12.
    """
    mass, n_sides = np.asarray(mass, float), np.asarray(n_sides)
    c = np.where(n_sides == 0, 1.0, np.cos(np.pi / np.maximum(n_sides, 1)))
    izz = mass * np.asarray(radius) ** 2 * (1.0 + 2.0 * c * c) / 6.0
    ixx = 0.5 * izz + mass * np.asarray(thickness) ** 2 / 12.0
    return np.stack([ixx, ixx, izz], axis=-1)


def contact_law(c: ContactSettings, h_min_m: float) -> ContactLaw:
    """The kernels' contact constants from the settings (h_min_m: the thinnest floe)."""
    law = ContactLaw()
    law.hertz = 1 if c.model == "hertz" else 0
    law.k_floe, law.k_body = calibration.normal_stiffnesses(
        c.model, c.stiffness_from, c.normal_stiffness_n_m, c.youngs_modulus_pa, c.poisson_ratio,
        h_min_m)
    law.kt_ratio = calibration.tangential_ratio(c.poisson_ratio)
    law.damping = calibration.damping_factor(c.model, c.restitution)
    law.mu_floe = c.friction_ice_ice
    law.mu_body = c.friction_ice_body
    return law


def water_law(w: WaterSettings) -> Water:
    """The kernels' water constants from the settings."""
    s = Water()
    s.rho = w.density_kg_m3
    s.g = GRAVITY_M_S2
    s.c_form = w.form_drag
    s.c_skin = w.skin_drag
    s.c_vert = w.heave_drag
    if w.form_drag_width not in FORM_DRAG_WIDTHS:
        raise ValueError(f"form_drag_width: allowed {', '.join(FORM_DRAG_WIDTHS)}")
    s.projected_width = 1 if w.form_drag_width == "projected" else 0
    if w.free_surface not in FREE_SURFACES:
        raise ValueError(f"free_surface: allowed {', '.join(FREE_SURFACES)}")
    s.free_surface = 1 if w.free_surface == "double_body" else 0
    return s


def default_device() -> str:
    return "cuda:0" if wp.is_cuda_available() else "cpu"


def check_device(device: str, option: str, given: str | None = None) -> str:
    """`device` (a Warp device name, e.g. "cuda:0"), if this machine has it; else a CaseError
    naming `option`, the value `given` there (default: `device`) and the devices there are."""
    available = [d.alias for d in wp.get_devices()]
    if device not in available:
        raise CaseError(option, f"{given or device}: no such device here (no CUDA GPU found); "
                                f"available: {', '.join(available)}")
    return device


class FloeModel:
    """The floes as rigid thin prisms: regular n-gons (0: a circle) of circumradius
    `radius_m`, thickness `thickness_m` and density `density_kg_m3` (each per floe or one
    for all), with the contact law and the water they feel.

    `host` holds numpy copies (mass kg, heave added mass kg, area m2, thickness m, radius m,
    n_sides, inradius m, density kg/m3); `mass`, `heave_added_mass` (a33, zero where
    water.floe_heave_added_mass is off), `inertia` (principal moments, kg m2), `n_sides`,
    `radius`, `thickness` and `area` are the device arrays the kernels read. `rest_speed_m_s` None
    keeps the fixed culling thresholds REST_SPEED_M_S and REST_FORCE_FRACTION; a speed sets
    both from it (see `rest_force_fraction`).

    `field` (per floe, 0 to n_fields - 1; default all 0) batches several ice fields in one
    model: the floes of different fields never meet, though their coordinates overlap
    (each field's neighbours come from its own group of the hash grid), so field k steps
    bit for bit as it would alone.
    """

    def __init__(self, n_sides, radius_m, thickness_m, density_kg_m3,
                 contact: ContactSettings | None = None, water: WaterSettings | None = None,
                 device: str | None = None, rest_speed_m_s: float | None = None, field=None):
        choose_atomics()
        self.device = d = device or default_device()
        self.contact = contact or ContactSettings()
        self.water = water or WaterSettings()
        n_sides = np.asarray(n_sides, np.int32)
        if np.any((n_sides != 0) & ((n_sides < 3) | (n_sides > MAX_SIDES))):
            raise ValueError(f"n_sides: allowed 0 (circle) or 3 to {MAX_SIDES}")
        self.n = n = len(n_sides)
        radius = np.broadcast_to(np.asarray(radius_m, float), n).copy()
        thick = np.broadcast_to(np.asarray(thickness_m, float), n).copy()
        rho_i = np.broadcast_to(np.asarray(density_kg_m3, float), n).copy()
        c = np.where(n_sides == 0, 0.0, np.cos(np.pi / np.maximum(n_sides, 1)))
        area = np.where(n_sides == 0, np.pi * radius ** 2,
                        0.5 * n_sides * radius ** 2 * np.sin(2 * np.pi / np.maximum(n_sides, 1)))
        mass = rho_i * area * thick
        a33 = (calibration.heave_added_mass(self.water.density_kg_m3, area)
               if self.water.floe_heave_added_mass else np.zeros(n))
        self.radius_max = float(radius.max()) if n else 0.0
        self.host = dict(mass=mass, heave_added_mass=a33, area=area, thickness=thick, radius=radius,
                         n_sides=n_sides, inradius=np.where(n_sides == 0, radius, radius * c), density=rho_i)
        f64 = wp.float64
        self.mass = wp.array(mass, dtype=f64, device=d)
        self.heave_added_mass = wp.array(a33, dtype=f64, device=d)
        self.inertia = wp.array(prism_inertia(mass, n_sides, radius, thick), dtype=wp.vec3d, device=d)
        self.n_sides = wp.array(n_sides, dtype=wp.int32, device=d)
        self.radius = wp.array(radius, dtype=f64, device=d)
        self.thickness = wp.array(thick, dtype=f64, device=d)
        self.area = wp.array(area, dtype=f64, device=d)
        field = np.zeros(n, np.int32) if field is None else np.asarray(field, np.int32)
        if field.shape != (n,) or (n and field.min() < 0):
            raise ValueError("field: one index >= 0 per floe")
        self.n_fields = int(field.max()) + 1 if n else 1
        self.field = wp.array(field, dtype=wp.int32, device=d)
        self.law = contact_law(self.contact, float(thick.min()) if n else 1.0)
        self.water_law = water_law(self.water)
        if rest_speed_m_s is None:
            self.rest_speed_m_s = REST_SPEED_M_S
            self.rest_force_fraction = REST_FORCE_FRACTION
        else:
            # at rest below the speed, and in equilibrium below the heave spring's force at
            # the swing a floe at that speed reaches, m omega_h v_rest (the slowest-heaving
            # floe's omega_h, so no floe sleeps sooner than that)
            self.rest_speed_m_s = float(rest_speed_m_s)
            omega = float(self.heave_omega().min()) if n else 0.0
            self.rest_force_fraction = omega * self.rest_speed_m_s / GRAVITY_M_S2

    def floating_z(self) -> np.ndarray:
        """Each floe's centroid height (m) floating level at rest: h / 2 - h rho_i / rho_w."""
        draft = self.host["thickness"] * self.host["density"] / self.water.density_kg_m3
        return 0.5 * self.host["thickness"] - draft

    def contact_stiffness(self) -> float:
        """The largest normal stiffness (N/m) a contact can have (Hertz: at 5 % of h)."""
        h_max = float(self.host["thickness"].max()) if self.n else 1.0
        return calibration.max_stiffness(self.contact.model, self.law.k_floe, self.law.k_body,
                                         self.radius_max, h_max)

    def heave_omega(self) -> np.ndarray:
        """Each floe's heave frequency sqrt(rho_w g A / (m + a33)) (rad/s)."""
        rho_i = self.host["mass"] / (self.host["area"] * self.host["thickness"])
        return calibration.heave_omega(self.water.density_kg_m3, rho_i, self.host["thickness"],
                                       self.host["heave_added_mass"] / self.host["area"])

    def stable_dt(self, safety: float = 0.1) -> float:
        """The contact step (s): `safety` over the highest of the contact and heave
        frequencies (calibration.time_step)."""
        if self.n == 0:
            return 1e-3
        heave = float(self.heave_omega().max())
        return calibration.time_step(float(self.host["mass"].min()), self.contact_stiffness(),
                                     heave, safety)
