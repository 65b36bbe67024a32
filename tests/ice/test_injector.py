"""The injector: cover within 0.5 points, no overlaps, determinism, for every shape and region.

Cover and overlap are recomputed here from the outlines in ice.nc with shapely, not taken
from the file's attributes or the injector's own geometry code.
"""

import json
import math

import numpy as np
import pytest
import shapely
import xarray as xr

from solver.ice import field_seed, inject_case

from helpers.cases import CHANNEL, FIELD, make_case
from helpers.outlines import floe_polygons, outline_concentration, overlapping_pairs, region_polygon

TOL = 0.005  # concentration tolerance: 0.5 percentage points
SHAPES = [dict(shape="circle", side_m=None, diameter_m=0.3),
          dict(shape="square", side_m=0.3),
          dict(shape="triangle", side_m=0.4),
          dict(shape="polygon", n_sides=6, side_m=0.15)]


def check_field(ds: xr.Dataset, target: float, patch=None) -> None:
    polys = floe_polygons(ds)
    assert len(polys) == ds.attrs["n_floes"] > 0
    assert overlapping_pairs(polys) == []
    region = region_polygon(ds)
    assert shapely.contains(region, polys).all()
    if patch is not None:
        box = shapely.box(patch["x_min_m"], patch["y_min_m"], patch["x_max_m"], patch["y_max_m"])
        assert not shapely.intersects(polys, box).any()
    assert abs(outline_concentration(ds) - target) <= TOL
    assert abs(ds.attrs["achieved_concentration"] - target) <= TOL
    assert ds.attrs["target_concentration"] == target


def write(tmp_path, case, name="ice.nc"):
    return inject_case(case, tmp_path / name)


@pytest.mark.parametrize("spec", SHAPES, ids=lambda s: s["shape"])
@pytest.mark.parametrize("target", [0.01, 0.10, 0.40])
def test_each_shape_reaches_the_cover_without_overlap(tmp_path, spec, target):
    region = FIELD if target > 0.01 else {**FIELD, "x_min_m": -12.0, "x_max_m": 12.0}
    case = make_case(**spec, concentration=target, region=region)
    ds = write(tmp_path, case)
    check_field(xr.load_dataset(tmp_path / "ice.nc"), target, case["ice"]["ice_free_patch"])
    assert ds.attrs["packing_method"] == ("lattice" if target > 0.35 else "random")


@pytest.mark.parametrize("spec", SHAPES, ids=lambda s: s["shape"])
def test_lattice_packs_beyond_random_jamming(tmp_path, spec):
    """55 % is beyond what random sequential addition reaches for any of these shapes."""
    target = 0.55
    case = make_case(**spec, concentration=target, region=FIELD, ice_free_patch=None,
                     packing={"method": "lattice", "relax_sweeps": 3})
    write(tmp_path, case)
    check_field(xr.load_dataset(tmp_path / "ice.nc"), target)


def test_dense_square_channel(tmp_path):
    """The V1 kind of field: aligned squares at 65.22 % in a channel, lightly jittered."""
    case = make_case(side_m=0.067778, thickness_m=0.049207, concentration=0.6522,
                     orientation_spread_deg=0, region=CHANNEL, ice_free_patch=None,
                     packing={"method": "lattice", "relax_sweeps": 2, "jitter": 0.5})
    ds = write(tmp_path, case)
    check_field(xr.load_dataset(tmp_path / "ice.nc"), 0.6522)
    # Aligned: every orientation is the mean, modulo the square's 90 deg symmetry.
    assert np.allclose(np.mod(ds.orientation.values + 1e-9, math.pi / 2), 1e-9)
    assert ds.attrs["orientation_spread_deg"] == 0
    # Channel geometry: 1.0 m wide, 3.0 m long from x = 4 m, centred on y = 0.
    assert ds.attrs["region_area_m2"] == pytest.approx(3.0)
    assert float(ds.region_outline_x.min()) == 4.0 and float(ds.region_outline_y.max()) == 0.5


def test_squares_pack_to_85_percent(tmp_path):
    case = make_case(side_m=0.2, concentration=0.85, orientation_spread_deg=0, ice_free_patch=None,
                     packing={"method": "lattice", "relax_sweeps": 1})
    write(tmp_path, case)
    check_field(xr.load_dataset(tmp_path / "ice.nc"), 0.85)


def test_orientation_spread_bounds_the_angles(tmp_path):
    case = make_case(side_m=0.3, orientation_deg=20.0, orientation_spread_deg=30.0)
    ds = write(tmp_path, case)
    theta = np.degrees(ds.orientation.values)
    assert theta.min() >= 5.0 - 1e-9 and theta.max() <= 35.0 + 1e-9
    assert theta.max() - theta.min() > 25.0  # the spread is used, not just allowed
    assert ds.attrs["orientation_spread_deg"] == 30.0


def test_per_floe_variables_have_units_and_agree(tmp_path):
    case = make_case(shape="triangle", side_m=0.4, density_kg_m3=910.0)
    ds = write(tmp_path, case)
    for name, var in ds.variables.items():
        assert "units" in var.attrs, name
    tri_area = math.sqrt(3) / 4 * 0.4 ** 2
    assert np.allclose(ds.top_area, tri_area)
    assert np.allclose(ds.mass, tri_area * 0.05 * 910.0)
    assert np.allclose(ds.circumradius, 0.4 / math.sqrt(3))
    assert set(ds.shape.values) == {"triangle"} and set(ds.n_sides.values) == {3}
    assert ds.outline_x.dims == ("floe", "vertex")
    # The centre is the outline's centroid.
    assert np.allclose(ds.outline_x.mean("vertex"), ds.x) and np.allclose(ds.outline_y.mean("vertex"), ds.y)
    assert json.loads(ds.attrs["ice_config"]) == case["ice"]


def test_circle_outlines_are_nan_padded_to_a_common_width(tmp_path):
    ds = write(tmp_path, make_case(shape="circle", side_m=None, diameter_m=0.3))
    assert ds.sizes["vertex"] == 64 and not np.isnan(ds.outline_x).any()
    assert np.allclose(ds.circumradius, 0.15)


def test_open_water_case_writes_an_empty_field(tmp_path):
    from solver.config import complete_case
    ds = write(tmp_path, complete_case({"id": "ow", "ice": None}))
    assert ds.sizes["floe"] == 0 and ds.attrs["achieved_concentration"] == 0.0


def _comparable(ds: xr.Dataset) -> dict:
    return {k: v for k, v in ds.attrs.items() if not k.startswith("provenance_")}


def test_same_case_and_seed_give_identical_files(tmp_path):
    case = make_case(shape="triangle", side_m=0.4, concentration=0.4)
    write(tmp_path, case, "a.nc")
    write(tmp_path, case, "b.nc")
    a, b = xr.load_dataset(tmp_path / "a.nc"), xr.load_dataset(tmp_path / "b.nc")
    xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
    assert _comparable(a) == _comparable(b)
    assert a.attrs["provenance_git_revision"]  # provenance is there, just not compared


def test_realization_and_seed_change_the_field(tmp_path):
    case = make_case(side_m=0.3)
    a = write(tmp_path, case, "a.nc")
    b = write(tmp_path, {**case, "realization": 1}, "b.nc")
    c = write(tmp_path, {**case, "ice": {**case["ice"], "seed": 1}}, "c.nc")
    assert not np.array_equal(a.x.values, b.x.values)
    assert not np.array_equal(a.x.values, c.x.values)
    assert len({a.attrs["seed"], b.attrs["seed"], c.attrs["seed"]}) == 3


def test_seed_depends_on_the_ice_section_and_realization_only():
    case = make_case()
    other_ship = {**case, "manoeuvre": {**case["manoeuvre"], "rudder_angle_deg": 15}}
    assert field_seed(case["ice"], 0) == field_seed(other_ship["ice"], 0)
    assert field_seed(case["ice"], 0) != field_seed({**case["ice"], "thickness_m": 0.06}, 0)
    assert 0 <= field_seed(case["ice"], 3) < 2 ** 63


def test_paper_fields_reach_their_targets_without_overlap(paper_fields):
    """Acceptance: the V1 channel, the three S shapes at 10 % and the R field at 40 %."""
    targets = {"V1": 0.6522, "shape-circle": 0.10, "shape-square": 0.10, "shape-triangle": 0.10,
               "rudder-35deg": 0.40}
    for case, target in targets.items():
        ds = paper_fields[case]
        polys = floe_polygons(ds)
        assert overlapping_pairs(polys) == [], case
        assert abs(outline_concentration(ds) - target) <= TOL, case
        assert shapely.contains(region_polygon(ds), polys).all(), case


def test_paper_R_field_is_its_area_at_40_percent(paper_fields):
    """The R field, 77 m x 79 m (sized to hold the R sweep's turns; the study's "about 7 540
    floes" made 56 m x 54 m, which the 15 and 25 deg turns left): 6083 x 0.40 / 0.16 =
    15 207.5 floes, N = round(c A / a) within half a floe (the half rounds down in floats)."""
    n = paper_fields["rudder-35deg"].attrs["n_floes"]
    assert n == 15207 and abs(n - 77 * 79 * 0.40 / 0.16) <= 0.5 + 1e-9
