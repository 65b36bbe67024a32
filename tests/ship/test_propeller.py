"""The Goldstein body-force disk returns T and Q when integrated over the disk by an
independent quadrature (no renormalisation), within 0.5 %."""

import numpy as np
import pytest

from solver.ship.propeller import GoldsteinDisk

DISK = GoldsteinDisk(hub_radius_m=0.037 / 2, tip_radius_m=0.244 / 2, thickness_m=0.1)
T, Q = 65.191, 1.761  # the study's mean disk loads at 35 deg rudder in ice (N, N m)


def test_cartesian_quadrature_over_the_disk_gives_back_thrust_and_torque():
    # A uniform Cartesian grid over the disk's bounding box (not the radial form the
    # constants were derived in): midpoint rule in y, z and along the axis x.
    n, rp, d = 801, DISK.tip_radius_m, DISK.thickness_m
    h = 2 * rp / n
    yz = -rp + h * (np.arange(n) + 0.5)
    y, z = np.meshgrid(yz, yz, indexing="ij")
    xs = -d / 2 + d / 8 * (np.arange(8) + 0.5)
    thrust = torque = 0.0
    for x in xs:
        pts = np.stack([np.full_like(y, x), y, z], -1)
        f = DISK.force_density(pts, (0, 0, 0), (1, 0, 0), T, Q)
        dv = h * h * d / 8
        thrust += f[..., 0].sum() * dv
        torque += (y * f[..., 2] - z * f[..., 1]).sum() * dv   # (r x f) . x
    assert thrust == pytest.approx(T, rel=0.005)
    assert torque == pytest.approx(Q, rel=0.005)


def test_distribution_vanishes_at_hub_and_tip_and_peaks_between():
    r = np.linspace(DISK.hub_radius_m, DISK.tip_radius_m, 1001)
    fx = DISK.axial_density(r, T)
    assert fx[0] == 0.0 and fx[-1] == 0.0 and fx.min() >= 0.0
    r_star = (r[np.argmax(fx)] - DISK.hub_radius_m) / (DISK.tip_radius_m - DISK.hub_radius_m)
    assert r_star == pytest.approx(2 / 3, abs=2e-3)  # maximum of r* sqrt(1 - r*)
    assert DISK.axial_density(DISK.tip_radius_m * 1.1, T) == 0.0


def test_actuator_disk_slipstream_obeys_momentum_theory():
    from solver.ship.propeller import ActuatorDisk

    disk = ActuatorDisk(radius_m=0.122, rho_kg_m3=997.0)
    va = 1.22 * (1 - 0.3)           # an advance speed behind the hull (wake fraction 0.3)
    dv = disk.far_wake_increase(T, va)
    c_t = T / (0.5 * 997.0 * disk.area_m2 * va ** 2)
    assert dv == pytest.approx(va * (np.sqrt(1 + c_t) - 1), rel=1e-12)
    # half at the disk, all of it far behind, none far ahead
    assert disk.axial_increase(0.0, T, va) == pytest.approx(0.5 * dv, rel=1e-12)
    assert disk.axial_increase(1e4, T, va) == pytest.approx(dv, rel=1e-6)
    assert disk.axial_increase(-1e4, T, va) == pytest.approx(0.0, abs=1e-6 * dv)
    # momentum and continuity in the far wake: T = rho A_inf (V_a + dV) dV
    r_inf = disk.far_wake_radius(T, va)
    a_inf = np.pi * r_inf ** 2
    assert 997.0 * a_inf * (va + dv) * dv == pytest.approx(T, rel=1e-12)
    assert a_inf * (va + dv) == pytest.approx(disk.area_m2 * (va + 0.5 * dv), rel=1e-12)
