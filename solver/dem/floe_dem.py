"""One DEM run's parts wired together: a model, its state, the bodies, a stepper and the
diagnostics (no logic of its own)."""

from __future__ import annotations

from .bodies import Bodies
from .diagnostics import Diagnostics
from .model import ContactSettings, FloeModel, WaterSettings
from .state import FloeState
from .stepper import Stepper


class FloeDEM:
    """Floes as 6-DOF rigid prisms with buoyancy, drag and contacts, stepped on one device:
    `model` (FloeModel: what does not change), `state` (FloeState: what does), `bodies`
    (Bodies: walls and the hull mesh), `stepper` (Stepper) and `diagnostics`
    (Diagnostics). The arguments are those of the parts: x (m), yaw (rad), z (m) and fixed
    of FloeState; n_sides to rest_speed_m_s and field of FloeModel; mesh_moving and zone_x_m
    of Bodies; dt (s), dt_safety, interval_s to track_energy of Stepper.
    """

    def __init__(self, x, yaw, n_sides, radius_m, thickness_m, density_kg_m3,
                 contact: ContactSettings | None = None, water: WaterSettings | None = None,
                 device: str | None = None, dt: float | None = None, dt_safety: float = 0.1,
                 z=None, *, fixed=None, rest_speed_m_s: float | None = None,
                 interval_s: float | None = None, multirate: bool = True, cull: bool = False,
                 cull_interval: int = 10, track_energy: bool = False, mesh_moving: bool = False,
                 zone_x_m: float = 0.0, field=None):
        self.model = FloeModel(n_sides, radius_m, thickness_m, density_kg_m3, contact, water,
                               device, rest_speed_m_s, field)
        self.state = FloeState(self.model, x, yaw, z, fixed)
        self.bodies = Bodies(self.model, mesh_moving, zone_x_m)
        self.stepper = Stepper(self.model, self.state, self.bodies, dt, dt_safety, interval_s,
                               multirate, cull, cull_interval, track_energy)
        self.diagnostics = Diagnostics(self.model, self.state)
