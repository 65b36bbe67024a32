"""MMG manoeuvring model: symmetry, straight running and the self-propulsion balance."""

import dataclasses
import math

import numpy as np
import pytest

from solver.ship.mmg import forces, kvlcc2_l7, simulate


def symmetric(ship):
    """The same ship with the propeller's port-starboard asymmetries removed."""
    return dataclasses.replace(ship, gamma_r_pos=ship.gamma_r_neg, c2_pos=ship.c2_neg)


def test_zero_rudder_holds_a_straight_course():
    out = simulate(kvlcc2_l7(), 60.0, 0.05, 1.17, 10.0, lambda t, s: 0.0)
    assert np.all(out["y0"] == 0.0) and np.all(out["psi"] == 0.0) and np.all(out["r"] == 0.0)


def test_port_and_starboard_turns_mirror_each_other():
    ship = symmetric(kvlcc2_l7())
    stbd = simulate(ship, 120.0, 0.05, 1.17, 10.0, lambda t, s: 35.0 if t >= 5 else 0.0)
    port = simulate(ship, 120.0, 0.05, 1.17, 10.0, lambda t, s: -35.0 if t >= 5 else 0.0)
    assert np.abs(stbd["psi"]).max() > math.pi           # it turned
    assert np.allclose(stbd["x0"], port["x0"], atol=1e-9)
    assert np.allclose(stbd["y0"], -port["y0"], atol=1e-9)
    assert np.allclose(stbd["psi"], -port["psi"], atol=1e-12)
    assert stbd["psi"][-1] > 0                           # positive rudder: to starboard (MMG axes)


def test_straight_run_settles_where_thrust_balances_resistance():
    ship = kvlcc2_l7()
    out = simulate(ship, 2000.0, 0.2, 0.8, 10.0, lambda t, s: 0.0)
    u = out["u"][-1]
    x, _, _, _ = forces(ship, u, 0.0, 0.0, 0.0, 10.0)
    assert abs(out["u"][-1] - out["u"][-100]) < 1e-6      # steady
    assert abs(x) < 1e-6 * out["thrust"][-1]              # X_H + X_P = 0


def test_external_force_enters_the_equations():
    """A constant external surge force (ice resistance, later) lowers the steady speed."""
    ship = kvlcc2_l7()
    free = simulate(ship, 2000.0, 0.2, 1.0, 10.0, lambda t, s: 0.0)
    held = simulate(ship, 2000.0, 0.2, 1.0, 10.0, lambda t, s: 0.0,
                    external=lambda t, s: (-10.0, 0.0, 0.0))
    u = held["u"][-1]
    x, _, _, _ = forces(ship, u, 0.0, 0.0, 0.0, 10.0)
    assert u < free["u"][-1]
    assert x == pytest.approx(10.0, rel=1e-4)             # the hull and propeller carry it
