"""The realizations of a case run together (solver.simulate.simulate_batch): one batched DEM
of their ice fields, a hull each, the ships stepped together in one kernel launch. Each
realization's run.nc must be bit for bit the one it gets run alone (simulate_case) on the
same device, whichever of them ends first."""

import copy

import numpy as np
import pytest

from solver.config import load_study
from solver.ice import inject_case
from solver.simulate import check_batch, simulate_batch, simulate_case

REALIZATIONS = 3


def realizations(n: int = REALIZATIONS) -> list[dict]:
    """The quick study's 35 deg turn in 300 floes, n fields; it stops at 2.2 deg of heading
    change, which the fields reach at different times (one not before its 8 s end)."""
    base = load_study("configs/quick.yaml").cases["rudder-35deg"]
    cases = []
    for k in range(n):
        case = copy.deepcopy(base)
        case["id"], case["realization"] = f"rudder-35deg-r{k}", k
        case["manoeuvre"]["duration_s"] = 8.0
        case["manoeuvre"]["stop_heading_change_deg"] = 2.2
        cases.append(case)
    return cases


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("batch")
    cases = realizations()
    ices = [inject_case(copy.deepcopy(c), tmp / f"ice-{k}.nc") for k, c in enumerate(cases)]
    alone = [simulate_case(c, i, device="cpu") for c, i in zip(cases, ices)]
    paths = [tmp / f"run-{k}.nc" for k in range(len(cases))]
    batched = simulate_batch(cases, ices, paths, device="cpu")
    return alone, batched, paths


def differences(a, b) -> list[str]:
    out = [name for name in a.variables
           if not np.array_equal(a[name].values, b[name].values,
                                 equal_nan=a[name].dtype.kind == "f")]
    out += [f"attr {k}" for k in a.attrs
            if not k.startswith("provenance_") and a.attrs[k] != b.attrs.get(k)]
    return out


@pytest.mark.slow
def test_each_batched_realization_is_bit_for_bit_its_run_alone(runs):
    alone, batched, paths = runs
    for a, b, path in zip(alone, batched, paths):
        assert differences(a, b) == [], a.attrs["case_id"]
        assert path.exists()
        assert b.attrs["provenance_batch"] == '["rudder-35deg-r0", "rudder-35deg-r1", "rudder-35deg-r2"]'
    # the batch ran on past the fields that ended first, and they recorded nothing more
    ends = [float(a.time[-1]) for a in alone]
    assert min(ends) < max(ends) == pytest.approx(8.0)
    # a control: the fields differ, so a kernel reading another field's values would show
    assert not np.array_equal(alone[0].ice_resistance.values[:30], alone[1].ice_resistance.values[:30])
    assert float(alone[0].ice_resistance.max()) > 0.0


def test_a_batch_holds_the_realizations_of_one_case_only():
    cases = realizations(2)
    check_batch(cases)
    other = copy.deepcopy(cases[1])
    other["manoeuvre"]["rudder_angle_deg"] = 15.0
    with pytest.raises(ValueError, match="realizations of one case"):
        check_batch([cases[0], other])
    open_water = [copy.deepcopy(c) for c in cases]
    for c in open_water:
        c["ice"] = None
    with pytest.raises(ValueError, match="needs ice"):
        check_batch(open_water)


@pytest.mark.skipif(not __import__("warp").is_cuda_available(), reason="needs a CUDA GPU")
def test_a_batch_on_cuda_gives_each_realization_its_cuda_run_alone(tmp_path):
    """The same on the GPU, where the batch is the workflow's default (batch_realizations:
    auto): the deterministic atomics keep each field's sums in one order."""
    cases = realizations(2)
    ices = [inject_case(copy.deepcopy(c), tmp_path / f"ice-{k}.nc") for k, c in enumerate(cases)]
    alone = [simulate_case(c, i, device="cuda:0") for c, i in zip(cases, ices)]
    for a, b in zip(alone, simulate_batch(cases, ices, device="cuda:0")):
        assert differences(a, b) == [], a.attrs["case_id"]
