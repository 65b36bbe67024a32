"""The floe DEM's water loads: a floe floating level at its draft, heaving at the hydrostatic
period with and without its heave added mass, on every Warp device present."""

import dataclasses
import math

import numpy as np
import pytest

from solver.dem import FloeDEM

from helpers.dem import DEVICES, RHO_I, RHO_W, STILL, Z_EQ, G, H


def up_crossings(t, s):
    """Times where s crosses zero upwards, linearly interpolated between steps."""
    k = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
    return t[k] - s[k] * (t[k + 1] - t[k]) / (s[k + 1] - s[k])


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("n_sides", [0, 3, 4])
@pytest.mark.parametrize("added_mass", [True, False])
def test_floe_settles_at_its_draft_and_heaves_at_the_hydrostatic_period(device, n_sides, added_mass):
    # Undamped, released 2 mm high: period 2 pi sqrt((m + a33) / (rho_w g A)), a33 = (4/3)
    # rho_w a_eq^3 with a_eq = sqrt(A / pi), or a33 = 0 with the switch off; the mean of
    # the interpolated up-crossings' gaps over about 10 cycles, within 1 % (symplectic Euler
    # at 0.05 / omega lengthens it by about (omega dt)^2 / 24, 1e-4).
    still = dataclasses.replace(STILL, floe_heave_added_mass=added_mass)
    dem = FloeDEM([[0.0, 0.0]], [0.3], [n_sides], [0.2], H, RHO_I, water=still, device=device,
                  z=[Z_EQ + 0.002], dt_safety=0.05)
    area = math.pi * 0.2 ** 2 if n_sides == 0 else 0.5 * n_sides * 0.2 ** 2 * math.sin(2 * math.pi / n_sides)
    a33 = 4.0 / 3.0 * RHO_W * math.sqrt(area / math.pi) ** 3 if added_mass else 0.0
    expected = 2 * math.pi * math.sqrt((RHO_I * area * H + a33) / (RHO_W * G * area))
    assert dem.model.host["heave_added_mass"][0] == pytest.approx(a33, rel=1e-12)
    z = []
    for _ in range(int(10.5 * expected / dem.stepper.dt)):
        dem.stepper.step()
        z.append(dem.state.x.numpy()[0, 2])
    t = dem.stepper.dt * np.arange(1, len(z) + 1)
    ups = up_crossings(t, np.array(z) - Z_EQ)
    assert len(ups) >= 9
    assert np.diff(ups).mean() == pytest.approx(expected, rel=0.01)
    # Damped by the heave drag, it settles at draft h rho_i / rho_w (within 1 %).
    # Quadratic drag damps slowly at small amplitude, so the draft is the mean over the
    # last 2 s, and the swing must have shrunk to a quarter: in 20 s without added mass,
    # and in 20 s ((m + a33) / m)^1.5 with it (the drag's decay rate of the swing goes as
    # rho_w C_vert A omega_h / (m + a33), omega_h as (m + a33)^-1/2).
    mass = RHO_I * area * H
    duration = 20.0 * ((mass + a33) / mass) ** 1.5
    water = dataclasses.replace(type(STILL)(), floe_heave_added_mass=added_mass)
    dem = FloeDEM([[0.0, 0.0]], [0.3], [n_sides], [0.2], H, RHO_I, water=water, device=device,
                  z=[Z_EQ + 0.004])
    z = []
    for _ in range(int(duration / dem.stepper.dt)):
        dem.stepper.step()
        z.append(dem.state.x.numpy()[0, 2])
    tail = np.array(z[-int(2.0 / dem.stepper.dt):])
    draft = 0.5 * H - tail.mean()
    assert draft == pytest.approx(H * RHO_I / RHO_W, rel=0.01)
    assert np.ptp(tail) < 0.25 * 2 * 0.004


@pytest.mark.parametrize("device", DEVICES)
def test_heaving_floe_closes_its_energy_books_with_the_added_mass(device):
    # Released 4 mm high with the heave drag on: kinetic (1/2 (m + a33) v_z^2 in heave) +
    # potential + dissipated stays at its start within 0.5 % of the heave energy (the books
    # close to second order in dt); left out, 1/2 a33 v_z^2 (a33 = 1.9 m here) would miss
    # most of the swing's kinetic energy, which the check at mid-swing sees.
    dem = FloeDEM([[0.0, 0.0]], [0.0], [4], [0.2], H, RHO_I, device=device, z=[Z_EQ + 0.004],
                  track_energy=True)
    a33 = dem.model.host["heave_added_mass"][0]
    assert a33 > 1.5 * dem.model.host["mass"][0]
    e0 = dem.diagnostics.energies()
    start = e0["kinetic_j"] + e0["potential_j"]
    swing = RHO_W * G * dem.model.host["area"][0] * 0.004 ** 2 / 2
    worst, quarter = 0.0, int(0.5 * math.pi / dem.model.heave_omega()[0] / dem.stepper.dt)
    for k in range(8 * quarter):
        dem.stepper.step()
        if k % quarter == 0 or k == 8 * quarter - 1:
            e = dem.diagnostics.energies()
            worst = max(worst, abs(e["kinetic_j"] + e["potential_j"] + e["dissipated_j"] - start))
    assert e["dissipated_j"] > 0.1 * swing
    assert worst < 0.005 * swing
