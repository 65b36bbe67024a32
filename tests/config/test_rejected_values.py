"""Values that must never pass: non-finite numbers, clamped steps, infeasible fields, and a
seeded fuzz of a valid case. Each goes through the CLI's `main()` in-process: exit code 2,
one line naming the key, and no file written."""

import copy
import random
import time
from pathlib import Path

import pytest
import yaml

from solver.cli import main
from solver.config.study import load_study
from solver.ice.injector import check_ice

ROOT = Path(__file__).resolve().parents[2]
QUICK = ROOT / "configs" / "quick.yaml"
NAN, INF = float("nan"), float("inf")


def valid_case() -> dict:
    """A small, fast, full case (286 random circles), as `cases --show` prints it."""
    case = load_study(QUICK).cases["shape-circle"]
    case.pop("id")
    return case


def quick_study() -> dict:
    return yaml.safe_load(QUICK.read_text())


def set_key(node: dict, dotted: str, value) -> dict:
    keys = dotted.split(".")
    for key in keys[:-1]:
        node = node[key]
    node[keys[-1]] = value
    return node


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith("error: "), err
    return err[0]


def refused_inject(tmp_path, capsys, case: dict, *expected: str) -> str:
    case_file = tmp_path / "case.yaml"
    case_file.write_text(yaml.safe_dump(case))
    out = tmp_path / "ice.nc"
    assert main(["inject", str(case_file), "-o", str(out)]) == 2
    line = one_error_line(capsys)
    for text in expected:
        assert text in line, line
    assert not out.exists() and not list(tmp_path.glob(".ice.nc.tmp*"))
    return line


def refused_study(tmp_path, capsys, study: dict, *expected: str) -> str:
    study_file = tmp_path / "study.yaml"
    study_file.write_text(yaml.safe_dump(study))
    assert main(["cases", str(study_file)]) == 2
    line = one_error_line(capsys)
    for text in expected:
        assert text in line, line
    return line


@pytest.mark.parametrize("key, allowed", [
    ("manoeuvre.rudder_angle_deg", "allowed range -35 <= rudder_angle_deg <= 35"),
    ("ice.thickness_m", "allowed range 0 < thickness_m <= 20"),
    ("ice.density_kg_m3", "allowed range 800 <= density_kg_m3 <= 990"),
    ("manoeuvre.duration_s", "allowed range 0 < duration_s <= 100000"),
    ("ice.concentration", "allowed range 0.01 <= concentration <= 1"),
    ("ice.diameter_m", "allowed range 0 < diameter_m <= 100"),
    ("dem.time_step_s", "allowed range 0 < time_step_s <= 1"),
    ("dem.ship_step_s", "allowed range 0 < ship_step_s <= 1"),
    ("output.progress_interval_s", "allowed range 0 < progress_interval_s"),
    ("ship.mass_kg", "allowed range 0 < mass_kg"),
    ("ship.propeller.x_from_ap_m", "must be a finite number"),
    ("ship.mmg.y_v", "must be a finite number"),
])
@pytest.mark.parametrize("value", [NAN, INF, -INF])
def test_non_finite_value_is_refused(tmp_path, capsys, key, allowed, value):
    case = valid_case()
    set_key(case, key, value)
    line = refused_inject(tmp_path, capsys, case, f"error: {key}: ", "must be a finite number", allowed)
    assert f"{value:g}" in line


def test_integer_too_large_for_a_float_is_refused(tmp_path, capsys):
    case = valid_case()
    case["ship"]["mass_kg"] = 10 ** 400
    refused_inject(tmp_path, capsys, case, "error: ship.mass_kg: ", "must be a finite number")


def test_nan_region_bound_names_itself(tmp_path, capsys):
    case = valid_case()
    case["ice"]["region"]["x_min_m"] = NAN
    refused_inject(tmp_path, capsys, case, "error: ice.region.x_min_m: nan: must be a finite number")


def test_nan_sweep_value_makes_no_case(tmp_path, capsys):
    study = quick_study()
    study["sweeps"]["rudder"]["parameters"]["manoeuvre.rudder_angle_deg"] = [15, NAN]
    refused_study(tmp_path, capsys, study, "error: sweeps.rudder.parameters.manoeuvre."
                  "rudder_angle_deg[1]: nan: must be a finite number; allowed range -35 <=")


def test_nan_in_a_named_case_names_its_path(tmp_path, capsys):
    study = quick_study()
    study["cases"]["V1"]["ice"]["concentration"] = NAN
    refused_study(tmp_path, capsys, study, "error: cases.V1.ice.concentration: nan: must be a finite")


def test_time_step_longer_than_the_coupling_interval(tmp_path, capsys):
    case = valid_case()
    case["dem"]["time_step_s"] = 1.0
    refused_inject(tmp_path, capsys, case, "error: dem.time_step_s: 1 is longer than the coupling "
                   "interval; allowed range 0 < time_step_s <= dem.ship_step_s (0.01)")


@pytest.mark.parametrize("section, key", [("output", "interval_s"), ("output", "snapshot_interval_s"),
                                          ("flow", "update_interval_s")])
def test_coupling_interval_longer_than_an_interval_it_counts(tmp_path, capsys, section, key):
    case = valid_case()
    case["dem"]["ship_step_s"] = 1.0
    case["output"]["snapshot_interval_s"] = case["output"]["interval_s"] = 2.0
    case["flow"]["update_interval_s"] = 2.0
    case[section][key] = 0.5
    refused_inject(tmp_path, capsys, case, f"error: dem.ship_step_s: 1 is longer than {section}.{key} "
                   f"(0.5); allowed range 0 < ship_step_s <= {section}.{key}")


def test_time_step_equal_to_the_coupling_interval_passes(tmp_path, capsys):
    study = quick_study()
    study["base"]["dem"] = {"time_step_s": 0.01, "ship_step_s": 0.01}
    study_file = tmp_path / "study.yaml"
    study_file.write_text(yaml.safe_dump(study))
    assert main(["cases", str(study_file)]) == 0


def test_negative_brash_thickness(capsys):
    assert main(["fsicr", str(QUICK), "V1", "--brash-thickness-m", "-1"]) == 2
    line = one_error_line(capsys)
    assert line == ("error: brash_thickness_m: -1 is not a brash thickness; allowed range "
                    "0 < H_M (full scale, m), a finite number")


@pytest.mark.parametrize("value", ["nan", "inf", "0"])
def test_non_finite_or_zero_brash_thickness(capsys, value):
    assert main(["fsicr", str(QUICK), "V1", f"--brash-thickness-m={value}"]) == 2
    assert "error: brash_thickness_m: " in one_error_line(capsys)


def test_study_concentration_beyond_the_densest_lattice(tmp_path, capsys):
    study = quick_study()
    study["cases"]["V1"]["ice"]["concentration"] = 1.0
    refused_study(tmp_path, capsys, study, "error: cases.V1.ice.concentration: 1 is above what lattice "
                  "packing of squares can reach here (whole floes of the densest lattice in the "
                  "region, less the ice-free patch); allowed range 0.01 to 0.9769")


def test_study_field_of_too_many_floes(tmp_path, capsys):
    study = quick_study()
    study["cases"]["V1"]["ice"].update(side_m=0.001, concentration=0.5)
    refused_study(tmp_path, capsys, study, "error: cases.V1.ice.concentration: 0.5 makes 1500000 floes",
                  "more than the 1000000 a field may have; allowed range 0.01 to 0.3333")


def test_study_floe_larger_than_the_channel(tmp_path, capsys):
    study = quick_study()
    study["cases"]["V1"]["ice"]["side_m"] = 1.5
    refused_study(tmp_path, capsys, study, "error: cases.V1.ice.side_m: 1.5: floes larger than the region")


# ---------------------------------------------------------------- seeded fuzz
def _leaves(node, prefix=()):
    for key, value in node.items():
        path = prefix + (key,)
        yield path
        if isinstance(value, dict):
            yield from _leaves(value, path)


def _mutate(case: dict, rng: random.Random) -> tuple[dict, str]:
    case = copy.deepcopy(case)
    path = rng.choice(list(_leaves(case)))
    parent = case
    for key in path[:-1]:
        parent = parent[key]
    old = parent[path[-1]]
    kind = rng.choice(["type", "sign", "nan", "inf", "-inf", "delete", "huge", "huge_int", "zero"])
    if kind == "delete":
        del parent[path[-1]]
    else:
        parent[path[-1]] = {
            "type": rng.choice(["text", [1, 2], {"a": 1}, True, None, 3]),
            "sign": -old if isinstance(old, (int, float)) and not isinstance(old, bool) else "-",
            "nan": NAN, "inf": INF, "-inf": -INF, "huge": 1e300, "huge_int": 10 ** 30, "zero": 0,
        }[kind]
    return case, f"{kind} {'.'.join(path)}"


# Inject only fields this small, so no input takes long; larger ones stop at validation.
FUZZ_INJECT_FLOES = 5000


def test_fuzz_mutated_cases_run_or_stop_with_one_line(tmp_path, capsys):
    rng = random.Random(19)
    base = valid_case()
    counts = {"accepted": 0, "injected": 0, "refused": 0}
    start = time.perf_counter()
    for i in range(200):
        case, what = _mutate(base, rng)
        study_file = tmp_path / f"study{i}.yaml"
        study_file.write_text(yaml.safe_dump({"study": "fuzz", "base": case}))
        rc = main(["cases", str(study_file), "--show", "base"])
        shown = capsys.readouterr()
        assert rc in (0, 2), what
        if rc == 2:
            lines = shown.err.strip().splitlines()
            assert len(lines) == 1 and lines[0].startswith("error: "), (what, shown.err)
            counts["refused"] += 1
            continue
        counts["accepted"] += 1
        full = yaml.safe_load(shown.out)
        ice = full.get("ice")
        if ice is not None:
            shape, region, _, _ = check_ice(ice)
            if ice["concentration"] * region.area_m2 / shape.area_m2 > FUZZ_INJECT_FLOES:
                continue
        case_file, out = tmp_path / f"case{i}.yaml", tmp_path / f"ice{i}.nc"
        case_file.write_text(shown.out)
        t0 = time.perf_counter()
        assert main(["inject", str(case_file), "-o", str(out)]) == 0, (what, capsys.readouterr().err)
        assert time.perf_counter() - t0 < 10, what
        assert out.exists(), what
        counts["injected"] += 1
        capsys.readouterr()
    elapsed = time.perf_counter() - start
    print(f"fuzz: {counts} in {elapsed:.1f} s")
    assert counts["accepted"] + counts["refused"] == 200
    assert counts["refused"] > 50 and counts["injected"] > 20
    assert elapsed < 60
