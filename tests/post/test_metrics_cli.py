"""`python -m solver metrics --ice`: the case's ice.nc for the coverage share. A case with
ice needs it; a bad one is refused with exit 2 and one line naming --ice, nothing written."""

from __future__ import annotations

import math

import pytest
import xarray as xr

from solver.cli import main
from solver.io import write_netcdf

from helpers import synthetic_runs as syn
from helpers import tracks
from helpers.commands import reject

X_RANGE, Y_RANGE = (-12.0, 45.0), (-42.0, 6.0)


@pytest.fixture
def files(tmp_path):
    ice = tracks.field_ice(X_RANGE, Y_RANGE)
    run = syn.circle_turn("R", diameter_m=37.239, speed_m_s=0.841, dt=0.1, ice=ice, turn_deg=380.0)
    other = syn.circle_turn("R2", dt=0.1, ice=tracks.field_ice((-12.0, 40.0), Y_RANGE), turn_deg=380.0)
    out = {"run": write_netcdf(run, tmp_path / "run.nc"),
           "ice": write_netcdf(tracks.rectangle_ice(tracks.case_of(run), X_RANGE, Y_RANGE),
                               tmp_path / "ice.nc"),
           "other_ice": write_netcdf(tracks.rectangle_ice(tracks.case_of(other), (-12.0, 40.0), Y_RANGE),
                                     tmp_path / "other-ice.nc"),
           "ow": write_netcdf(syn.circle_turn("OW", dt=0.1, turn_deg=380.0), tmp_path / "ow.nc")}
    return tmp_path, out


def test_metrics_with_ice(files):
    folder, f = files
    assert main(["metrics", str(f["run"]), "--ice", str(f["ice"]), "-o", str(folder / "m.nc")]) == 0
    with xr.open_dataset(folder / "m.nc") as m:
        assert float(m.ice_coverage_share) == 1.0
        assert m.ice_coverage_share.attrs["margin_beams"] == 2.0
    assert main(["metrics", str(f["ow"]), "-o", str(folder / "ow-m.nc")]) == 0   # open water: no --ice
    with xr.open_dataset(folder / "ow-m.nc") as m:
        assert math.isnan(float(m.ice_coverage_share))


@pytest.mark.parametrize("what,expected", [
    ("none", ["--ice", "case R has ice"]),
    ("missing", ["--ice", "no such file"]),
    ("run", ["--ice", "is a run.nc"]),
    ("other_ice", ["--ice", "was not made for case R",
                   "ice.region.x_max_m: 40.0 in the file, 45.0 in the case"]),
    ("output", ["-o", "is also an input of this command"]),
])
def test_bad_ice_is_refused_in_one_line(capsys, files, what, expected):
    folder, f = files
    out = folder / "m.nc"
    ice = {"none": None, "missing": folder / "nope.nc", "run": f["run"], "other_ice": f["other_ice"],
           "output": f["ice"]}[what]
    argv = ["metrics", str(f["run"]), "-o", str(f["ice"] if what == "output" else out)]
    if ice is not None:
        argv += ["--ice", str(ice)]
    reject(capsys, folder, argv, *expected)
