"""The floe DEM's water loads: a floe floating level at its draft, heaving at the hydrostatic
period, on every Warp device present."""

import math

import numpy as np
import pytest

from solver.dem import FloeDEM

from helpers.dem import DEVICES, RHO_I, RHO_W, STILL, Z_EQ, G, H


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("n_sides", [0, 3, 4])
def test_floe_settles_at_its_draft_and_heaves_at_the_hydrostatic_period(device, n_sides):
    # Undamped: period 2 pi sqrt(rho_i h / (rho_w g)) (no added mass in this model).
    dem = FloeDEM([[0.0, 0.0]], [0.3], [n_sides], [0.2], H, RHO_I, water=STILL, device=device,
                  z=[Z_EQ + 0.002], dt_safety=0.05)
    z = []
    for _ in range(1500):
        dem.stepper.step()
        z.append(dem.state.x.numpy()[0, 2])
    s = np.array(z) - Z_EQ
    t = dem.stepper.dt * np.arange(1, len(z) + 1)
    ups = t[1:][(s[:-1] < 0) & (s[1:] >= 0)]
    period = np.diff(ups).mean()
    assert period == pytest.approx(2 * math.pi * math.sqrt(RHO_I * H / (RHO_W * G)), rel=0.05)
    # Damped by the heave drag, it settles at draft h rho_i / rho_w (within 1 %).
    # Quadratic drag damps slowly at small amplitude, so the draft is the mean over the
    # last 2 s, and the swing must have shrunk to a quarter.
    dem = FloeDEM([[0.0, 0.0]], [0.3], [n_sides], [0.2], H, RHO_I, device=device,
                  z=[Z_EQ + 0.004])
    z = []
    for _ in range(int(20.0 / dem.stepper.dt)):
        dem.stepper.step()
        z.append(dem.state.x.numpy()[0, 2])
    tail = np.array(z[-int(2.0 / dem.stepper.dt):])
    draft = 0.5 * H - tail.mean()
    assert draft == pytest.approx(H * RHO_I / RHO_W, rel=0.01)
    assert np.ptp(tail) < 0.25 * 2 * 0.004
