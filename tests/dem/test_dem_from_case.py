"""The floe DEM built from a validated case and its ice file."""

import math

import numpy as np
import pytest


def test_dem_builds_from_a_case_and_its_ice_file(tmp_path):
    import xarray as xr

    from solver.dem import dem_from_case
    from solver.ice import inject_case

    from helpers.cases import make_case

    case = make_case(shape="triangle", side_m=0.4, concentration=0.3)
    inject_case(case, tmp_path / "ice.nc")
    ice = xr.load_dataset(tmp_path / "ice.nc")
    dem = dem_from_case(case, ice, device="cpu")
    assert dem.model.n == ice.sizes["floe"]
    assert np.allclose(dem.state.x.numpy()[:, :2], np.column_stack([ice.x, ice.y]))
    assert np.allclose(dem.model.mass.numpy(), ice.mass.values)
    # Level floes at rest float in equilibrium: the first step leaves them in place.
    dem.stepper.step(10)
    assert np.abs(dem.state.v.numpy()).max() < 1e-9
    assert dem.model.contact_stiffness() == case["contact"]["normal_stiffness_N_m"]
    case["contact"]["stiffness_from"] = "modulus"
    stiff = dem_from_case(case, ice, device="cpu")
    # K = (pi/4) E* h with E* = E / (1 - nu^2) against a rigid body (the larger of the two).
    assert stiff.model.contact_stiffness() == pytest.approx(
        math.pi / 4 * 290e6 / (1 - 0.3 ** 2) * 0.05, rel=1e-12)
