"""`python -m solver extent`: the field a sweep's manoeuvres need, and the paper study's
fields against it. Each case is run without ice (ship equations only, 1-2 s a case); the
check that the printed field holds the hull is the coverage share's own geometry
(solver.post.coverage.inside_with_margin), not the bounding box the tool computes."""

from __future__ import annotations

import copy
import re

import numpy as np
import pytest

from solver.cli import main
from solver.config import load_study
from solver.post.coverage import COVERAGE_MARGIN_BEAMS, coverage_window_s, hull_points_earth
from solver.post.field_extent import ALLOWANCE_M, open_water_extent
from solver.post.metrics import execute_time_s
from solver.simulate import simulate_case

from helpers.commands import ROOT

PAPER = ROOT / "configs" / "paper.yaml"


def _open_water_hull(case):
    """Hull waterline points over the coverage window of the case run without ice."""
    dry = copy.deepcopy(case)
    dry["ice"] = None
    run = simulate_case(dry, None, progress_stream=None)
    start, end = coverage_window_s(run, execute_time_s(run), bool(dry["manoeuvre"]["zigzag_deg"]),
                                   (0.0, 0.0))
    t = run["time"].values
    window = (t >= start - 1e-9) & (t <= end + 1e-9)
    return hull_points_earth(run)[window], float(run.attrs["beam_m"])


def _inside_by(points, region) -> float:
    """The least distance (m) of any point inside the rectangle from its edges (< 0: out)."""
    x, y = points[..., 0], points[..., 1]
    return float(np.min([x - region["x_min_m"], region["x_max_m"] - x,
                         y - region["y_min_m"], region["y_max_m"] - y]))


def test_extent_prints_a_field_that_holds_the_sweep_with_its_margin(capsys):
    assert main(["extent", str(ROOT / "configs" / "quick.yaml"), "--sweep", "rudder"]) in (0, None)
    out = capsys.readouterr().out
    region = {k: float(v) for k, v in re.findall(r"(\w+_m): (-?[\d.]+)", out.split("region:")[1])}
    study = load_study(ROOT / "configs" / "quick.yaml")
    need = COVERAGE_MARGIN_BEAMS * 1.093 + ALLOWANCE_M
    for cid in study.groups["rudder"]:
        points, beam = _open_water_hull(study.cases[cid])
        assert beam == pytest.approx(1.093, abs=1e-3)
        # within the margin plus allowance, and no more than a metre's rounding beyond it
        assert need - 1e-9 <= _inside_by(points, region)
    lo = min(_inside_by(_open_water_hull(study.cases[c])[0], region) for c in study.groups["rudder"])
    assert lo < need + 1.0


def test_extent_names_the_sweep_it_does_not_know(capsys):
    assert main(["extent", str(PAPER), "--sweep", "nosuch"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--sweep" in err[0] and "rudder" in err[0]


def test_open_water_extent_is_the_bounding_box_of_the_hull():
    case = load_study(PAPER).cases["V2"]
    box, beam = open_water_extent(case)
    points, _ = _open_water_hull(case)
    assert (box.x_min_m, box.x_max_m) == (points[..., 0].min(), points[..., 0].max())
    assert (box.y_min_m, box.y_max_m) == (points[..., 1].min(), points[..., 1].max())


@pytest.mark.parametrize("sweep", ["rudder", "shape", "modulus", "zigzag"])
def test_the_paper_fields_hold_every_manoeuvre_in_open_water(sweep):
    """Every case of the sweep keeps its whole waterline 2 beams and the 2 m allowance inside
    its field from the execute to the end of the coverage window, in open water. (In ice the
    study's metrics.nc coverage share is the check.)"""
    study = load_study(PAPER)
    for cid in study.groups[sweep]:
        case = study.cases[cid]
        if case["realization"] != 0:
            continue
        points, beam = _open_water_hull(case)
        margin = _inside_by(points, case["ice"]["region"])
        assert margin >= COVERAGE_MARGIN_BEAMS * beam + ALLOWANCE_M, (cid, margin)
