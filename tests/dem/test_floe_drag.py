"""Form drag on the width a floe's outline shows the flow: a square head-on and corner first
in a uniform current, a circle, and the old 2 R rule, against hand sums; and the heave
frequency the time step uses, with the heave added mass."""

import dataclasses
import math

import numpy as np
import pytest

from solver.dem import FloeDEM, FloeModel, WaterSettings

from helpers.dem import DEVICES, RHO_I, RHO_W, H


def drag_in_current(device, n_sides, radius, yaw, u, water):
    """The water's drag (N) on one floe at rest at its draft in a current u (m/s, earth
    frame), from one step of forces (a step too short to move it)."""
    dem = FloeDEM([[0.0, 0.0]], [yaw], [n_sides], [radius], H, RHO_I, water=water, device=device,
                  dt=1e-12)
    dem.state.water_velocity.assign(np.array([u]))
    dem.stepper.step()
    return dem.state.loss_force.numpy()[0], dem.model.host["area"][0]


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("heading_deg", [0.0, 45.0, 30.0])
@pytest.mark.parametrize("width_rule", ["projected", "circumradius"])
def test_square_form_drag_acts_on_its_width_across_the_current(device, heading_deg, width_rule):
    # A square of side s (circumradius s / sqrt 2), its edge normal on +x at yaw 0, in a
    # current of 0.3 m/s at heading_deg from +x. At rest at its draft d = h rho_i / rho_w,
    # every column has the same submerged length d, so the drag is along the current with
    # 1/2 rho_w (C_skin A + C_form W d) |u|^2, W = s (|cos| + |sin|) of the angle between the
    # current and the edge normal: s at 0 deg, s sqrt 2 at 45 deg; the old rule's W = 2 R =
    # s sqrt 2 at every heading. Within 1e-9 relative.
    side, speed = 0.2, 0.3
    water = WaterSettings(form_drag=1.0, skin_drag=0.0055, heave_drag=1.0, form_drag_width=width_rule)
    b = math.radians(heading_deg)
    u = speed * np.array([math.cos(b), math.sin(b), 0.0])
    drag, area = drag_in_current(device, 4, side / math.sqrt(2), 0.0, u, water)
    d = H * RHO_I / RHO_W
    width = side * (abs(math.cos(b)) + abs(math.sin(b))) if width_rule == "projected" else side * math.sqrt(2)
    expected = 0.5 * RHO_W * (0.0055 * area + 1.0 * width * d) * speed ** 2
    assert area == pytest.approx(side * side, rel=1e-12)
    assert np.linalg.norm(drag) == pytest.approx(expected, rel=1e-9)
    assert np.dot(drag, u) / (np.linalg.norm(drag) * speed) == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("device", DEVICES)
def test_turned_square_and_circle_drag(device):
    # The same square turned by 45 deg in a current along +x shows its diagonal, s sqrt 2;
    # a circle of radius R shows 2 R under either rule.
    side, speed, d = 0.2, 0.3, H * RHO_I / RHO_W
    water = WaterSettings(skin_drag=0.0)
    drag, _ = drag_in_current(device, 4, side / math.sqrt(2), math.pi / 4, [speed, 0.0, 0.0], water)
    assert drag[0] == pytest.approx(0.5 * RHO_W * side * math.sqrt(2) * d * speed ** 2, rel=1e-9)
    for rule in ("projected", "circumradius"):
        drag, _ = drag_in_current(device, 0, 0.1, 0.0, [0.0, speed, 0.0],
                                  dataclasses.replace(water, form_drag_width=rule))
        assert drag[1] == pytest.approx(0.5 * RHO_W * 0.2 * d * speed ** 2, rel=1e-9)


def test_heave_frequency_and_time_step_include_the_added_mass():
    # omega_h = sqrt(rho_w g A / (m + a33)) by hand, for the E field's disc (0.2314 m, 0.02 m,
    # 900 kg/m3); the old switch gives sqrt(rho_w g / (rho_i h)). The step is 0.1 over the
    # larger of that and the contact frequency sqrt(K / m), K = 1000 N/m.
    a, h = 0.2314 / 2, 0.02
    area, g = math.pi * a * a, 9.80665
    m = RHO_I * area * h
    a33 = 4.0 / 3.0 * RHO_W * a ** 3
    for added, inertia in ((True, m + a33), (False, m)):
        model = FloeModel([0], [a], h, RHO_I, water=WaterSettings(floe_heave_added_mass=added),
                          device="cpu")
        omega = math.sqrt(RHO_W * g * area / inertia)
        assert model.heave_omega()[0] == pytest.approx(omega, rel=1e-12)
        assert model.stable_dt(0.1) == pytest.approx(0.1 / max(omega, math.sqrt(1000.0 / m)), rel=1e-12)
