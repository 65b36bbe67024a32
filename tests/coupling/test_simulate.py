"""The coupled solver: with floes present but far from the ship's path, the free turn is the
open-water turn (through the coupled loop, not a shortcut); run.nc round-trips through
xarray with units on every variable."""

import copy

import numpy as np
import pytest
import xarray as xr

from solver.config import load_study
from solver.ice import inject_case
from solver.manoeuvre_metrics import turning_metrics
from solver.ship.build import ship_from_case
from solver.ship.manoeuvre import run_open_water
from solver.simulate import simulate_case


@pytest.fixture(scope="module")
def far_floes_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("far-floes")
    case = copy.deepcopy(load_study("configs/paper.yaml").cases["rudder-35deg-r0"])
    case["ice"]["region"] = {"kind": "field", "x_min_m": 150.0, "x_max_m": 160.0,
                             "y_min_m": 150.0, "y_max_m": 160.0}
    case["ice"]["ice_free_patch"] = None
    case["manoeuvre"]["stop_heading_change_deg"] = 200.0
    case["dem"]["ship_step_s"] = 0.05       # coarse coupling (both runs use it): a quick test
    ice = inject_case(copy.deepcopy(case), tmp / "ice.nc")
    simulate_case(case, ice, tmp / "run.nc", device="cpu")
    return case, tmp / "run.nc"


@pytest.mark.slow
def test_far_floes_leave_the_open_water_turn_unchanged(far_floes_run):
    case, path = far_floes_run
    run = xr.load_dataset(path)
    assert run.attrs["n_floes"] == 250
    assert float(np.abs(run.ice_resistance).max()) == 0.0
    coupled = turning_metrics(run.time, run.x0, run.y0, np.radians(run.heading), run.speed,
                              13.0, 180.0, 3600.0)
    open_case = copy.deepcopy(case)
    open_case["ice"] = None
    tr = run_open_water(ship_from_case(open_case), open_case)
    alone = turning_metrics(tr["t"], tr["x0"], tr["y0"], tr["heading"], np.hypot(tr["u"], tr["v"]),
                            13.0, 180.0, 3600.0)
    assert coupled.tactical_diameter_m == pytest.approx(alone.tactical_diameter_m, rel=1e-3)
    assert coupled.advance_m == pytest.approx(alone.advance_m, rel=1e-3)
    assert float(run.speed[-1]) == pytest.approx(float(np.hypot(tr["u"], tr["v"])[-1]), rel=1e-3)


@pytest.mark.slow
def test_run_file_round_trips_with_units_on_every_variable(far_floes_run, tmp_path):
    _, path = far_floes_run
    run = xr.load_dataset(path)
    again = tmp_path / "again.nc"
    run.to_netcdf(again)
    xr.testing.assert_identical(run, xr.load_dataset(again))
    for name, var in {**run.data_vars, **{k: run[k] for k in ("time", "snapshot_time")}}.items():
        assert var.attrs.get("units"), name
    for key in ("case_config", "time_step_s", "provenance_device", "provenance_git_revision",
                "provenance_versions", "provenance_wall_time_s"):
        assert key in run.attrs
    assert run.ice_force_zone.dims == ("time", "zone", "axis")
    assert run.floe_x.sizes["floe"] == 250


TOW_SPEED_M_S = 1.0   # the freeze tests' tow: quick V1's channel, twice V1's speed


def _quick_tow(tmp_path, duration_s, snapshot_s, dem, channel_length_m=None):
    """The quick config's V1 towed at TOW_SPEED_M_S with `dem` settings: (case, run)."""
    case = copy.deepcopy(load_study("configs/quick.yaml").cases["V1"])
    if channel_length_m is not None:
        case["ice"]["region"]["length_m"] = channel_length_m
    case["manoeuvre"].update(tow_speed_m_s=TOW_SPEED_M_S, duration_s=duration_s)
    case["dem"].update(dem)
    case["output"]["snapshot_interval_s"] = snapshot_s
    ice = inject_case(copy.deepcopy(case), tmp_path / "ice.nc")
    return case, simulate_case(case, ice, None, device="cpu")


@pytest.mark.slow
def test_a_tow_freezes_the_floes_its_stern_has_left_behind(tmp_path):
    """dem.freeze_behind_stern_m through the coupled loop: at every snapshot no more floes
    are frozen than lie behind the line (frozen floes stay put and the line only moves on),
    some are by the end, and the floes well behind it at a snapshot have not moved at the
    next one (bit for bit)."""
    freeze_m = 0.3
    _, run = _quick_tow(tmp_path, 11.0, 1.0, {"freeze_behind_stern_m": freeze_m},
                        channel_length_m=0.8)
    # the stern's x: midship x0 less half the length (heading 0 in a tow)
    line = run.x0.values - 0.5 * run.attrs["lpp_m"] - freeze_m
    stern = np.interp(run.snapshot_time.values, run.time.values, line)
    x, y = run.floe_x.values, run.floe_y.values
    frozen = np.interp(run.snapshot_time.values, run.time.values, run.floes_frozen.values)
    assert (frozen <= (x < stern[:, None]).sum(axis=1)).all()
    assert frozen[0] == 0 and run.floes_frozen.values[-1] > 10
    behind = x[-2] < stern[-2] - 0.05          # well behind the line at the last but one
    assert behind.sum() > 10
    assert np.array_equal(x[-1][behind], x[-2][behind])
    assert np.array_equal(y[-1][behind], y[-2][behind])


@pytest.mark.slow
def test_floes_far_from_the_hull_are_held_until_it_comes_back(tmp_path):
    """dem.freeze_beyond_hull_m through the coupled loop: a tow into a short channel whose
    far end starts beyond the distance. Floes ahead of the bow and still beyond it (by more
    than the hull moves between two freeze updates) have not moved since the snapshot
    before (bit for bit); every floe in the hull's path has moved by the end (released as
    the bow came near, then pushed aside)."""
    beyond_m = 0.3
    case, run = _quick_tow(tmp_path, 2.5, 0.25, {"freeze_beyond_hull_m": beyond_m})
    bow = np.interp(run.snapshot_time.values, run.time.values,
                    run.x0.values + 0.5 * run.attrs["lpp_m"])
    x, y = run.floe_x.values, run.floe_y.values
    ahead = x - bow[:, None]                     # heading 0: the gap ahead of the bow
    slack = TOW_SPEED_M_S * case["flow"]["update_interval_s"] + 0.01
    held = ahead[1:] > beyond_m + slack
    assert held[0].sum() > 100 and run.floes_frozen.values[1] > 100
    assert np.array_equal(x[1:][held], x[:-1][held]) and np.array_equal(y[1:][held], y[:-1][held])
    path = np.abs(y[0]) < 0.25 * run.attrs["beam_m"]
    assert path.sum() > 10 and bow[-1] > x[0][path].max() + 0.2   # the bow has passed them
    assert (np.hypot(x[-1] - x[0], y[-1] - y[0])[path] > 0.01).all()
