"""The floe DEM's bodies: a hull stem's edge against a floe's face, and a moving wall
compacting a channel of floes with its energy books closed."""

import math

import numpy as np
import pytest

from solver.dem import ContactSettings, FloeDEM

from helpers.dem import DEVICES, RHO_I, STILL, H
from helpers.meshes import prism_mesh


@pytest.mark.parametrize("device", DEVICES)
def test_hull_stem_striking_a_side_edge_gives_the_overlap_force(device):
    """A wedge's vertical edge pushed d into the middle of a square's side face: K d."""
    half = 0.2 * math.cos(math.pi / 4)
    depth = 0.004
    apex = half - depth
    span = 0.5 * math.tan(math.radians(20))
    v, t = prism_mesh([[apex, 0.0], [apex + 0.5, -span], [apex + 0.5, span]], -0.5, 0.5)
    dem = FloeDEM([[0.0, 0.0]], [0.0], [4], [0.2], H, RHO_I, water=STILL, device=device,
                  contact=ContactSettings(friction_ice_body=0.0), dt=1e-12)
    dem.bodies.set_mesh(v, t)
    assert dem.bodies.n_features > 0
    dem.stepper.step()
    fx = dem.bodies.body_force.numpy()[dem.bodies.mesh_body_id]
    assert fx[0] == pytest.approx(1000.0 * depth, rel=0.02)  # the reaction on the wedge
    assert abs(fx[1]) < 1e-6 * 1000.0 * depth


@pytest.mark.slow
def test_compaction_by_a_moving_wall_closes_the_energy_books():
    """2 000 V1 floes (1000 N/m) in a 2 m channel, compacted by a wall at 0.05 m/s for 3 s.

    Kinetic + potential (gravity and buoyancy) + elastic + dissipated (damping, friction
    slip and drag power, accumulated each step with the step's mean velocities) = work done
    by the wall, within 2 %; no contact deeper than 10 % of the thickness. At the default
    time step the books close to about 0.1 %.
    """
    from solver.config import complete_case
    from solver.ice import inject

    side, h, width = 0.067778, 0.049207, 2.0
    length = 2000 * side * side / 0.6522 / width
    ice = complete_case({"ice": {
        "shape": "square", "side_m": side, "thickness_m": h, "concentration": 0.6522,
        "orientation_spread_deg": 0, "packing": {"method": "lattice", "relax_sweeps": 2},
        "region": {"kind": "field", "x_min_m": 0.0, "x_max_m": length, "y_min_m": -width / 2,
                   "y_max_m": width / 2}}})["ice"]
    field = inject(ice)
    assert field.n_floes == 2000
    dem = FloeDEM(np.column_stack([field.x_m, field.y_m]), field.theta_rad, [4] * 2000,
                  field.shape.circumradius_m, h, 900.0, device="cpu", track_energy=True)
    dem.bodies.add_plane((0.0, 0.0, 0.0), (1.0, 0.0, 0.0))
    dem.bodies.add_plane((0.0, -width / 2, 0.0), (0.0, 1.0, 0.0))
    dem.bodies.add_plane((0.0, width / 2, 0.0), (0.0, -1.0, 0.0))
    dem.bodies.add_plane((length, 0.0, 0.0), (-1.0, 0.0, 0.0), velocity=(-0.05, 0.0, 0.0))
    e0 = dem.diagnostics.energies()
    start = e0["kinetic_j"] + e0["potential_j"] + e0["elastic_j"]
    deepest = 0.0
    for _ in range(6):
        dem.stepper.step(int(0.5 / dem.stepper.dt))
        deepest = max(deepest, float(dem.state.max_depth.numpy().max()))
    e = dem.diagnostics.energies()
    assert dem.bodies.body_force.numpy()[3, 0] > 0.0  # the floes push back on the moving wall (+x)
    total = e["kinetic_j"] + e["potential_j"] + e["elastic_j"] + e["dissipated_j"] - start
    assert e["body_work_j"] > 0.05 and e["dissipated_j"] > 0.0
    assert total == pytest.approx(e["body_work_j"], rel=0.02)
    assert deepest < 0.10 * h
    assert int(dem.state.n_contacts.numpy().sum()) > 100
