"""Bad files, paths and devices given to the command line: exit code 2, one line naming the
file or option and what is allowed, nothing written and no input changed. Everything fails
before a simulation starts, but for the runs --allow-other-ice and metrics ask for (0.1 s)."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from solver.cli import main

from helpers.cases import FIELD
from helpers.commands import ROOT, reject
from helpers.meshes import box_mesh, write_stl_ascii

SMALL_ICE = {"shape": "square", "side_m": 0.4, "thickness_m": 0.05, "concentration": 0.1,
             "region": FIELD}
SHORT = {"manoeuvre": {"duration_s": 0.1}}


def write_case(path: Path, ice=SMALL_ICE, **extra) -> Path:
    path.write_text(yaml.safe_dump({"id": "small", "ice": ice, **SHORT, **extra}))
    return path


@pytest.fixture(scope="module")
def made(tmp_path_factory) -> dict[str, Path]:
    """A small case, its ice.nc, an open-water case's ice.nc and a 0.1 s open-water run.nc."""
    folder = tmp_path_factory.mktemp("made")
    files = {"case": write_case(folder / "case.yaml"),
             "ow_case": write_case(folder / "ow.yaml", ice=None)}
    for name, case in (("ice", "case"), ("ow_ice", "ow_case")):
        files[name] = folder / f"{name}.nc"
        assert main(["inject", str(files[case]), "-o", str(files[name])]) == 0
    files["run"] = folder / "run.nc"
    assert main(["simulate", str(files["ow_case"]), "--ice", str(files["ow_ice"]),
                 "-o", str(files["run"])]) == 0
    return files


@pytest.fixture
def work(tmp_path, made) -> tuple[Path, dict[str, Path]]:
    """Copies of the made files in an empty folder of the test's own."""
    files = {name: tmp_path / path.name for name, path in made.items()}
    for name, path in made.items():
        files[name].write_bytes(path.read_bytes())
    return tmp_path, files


def bad_netcdf(folder: Path, kind: str, made_ice: Path) -> Path:
    """A file that is not a readable NetCDF: missing, truncated, text or a folder."""
    path = folder / f"{kind}.nc"
    if kind == "truncated":
        data = made_ice.read_bytes()
        path.write_bytes(data[: len(data) // 2])
    elif kind == "text":
        path.write_text("id: small\n")
    elif kind == "folder":
        path.mkdir()
    return path


BAD_NETCDF = {"missing": "no such file", "truncated": "not a readable NetCDF file (NetCDF: HDF error)",
              "text": "not a readable NetCDF file (NetCDF: Unknown file format)", "folder": "is a directory"}


# --- simulate --ice -----------------------------------------------------------------------

@pytest.mark.parametrize("kind", BAD_NETCDF)
def test_simulate_ice_file_unreadable(capsys, work, kind):
    folder, f = work
    ice = bad_netcdf(folder, kind, f["ice"])
    reject(capsys, folder, ["simulate", str(f["case"]), "--ice", str(ice), "-o", str(folder / "out.nc")],
           "--ice", str(ice), BAD_NETCDF[kind])


def test_simulate_run_nc_given_as_ice(capsys, work):
    folder, f = work
    reject(capsys, folder, ["simulate", str(f["case"]), "--ice", str(f["run"]), "-o", str(folder / "out.nc")],
           "--ice", str(f["run"]), "is a run.nc", "not an ice field")


def test_simulate_netcdf_that_is_no_ice_field(capsys, work):
    folder, f = work
    other = folder / "metrics.nc"
    assert main(["metrics", str(f["run"]), "-o", str(other)]) == 0
    reject(capsys, folder, ["simulate", str(f["case"]), "--ice", str(other), "-o", str(folder / "out.nc")],
           "--ice", "is not an ice field (no ice_config")


def test_simulate_ice_of_another_ice_section_names_both(capsys, work):
    folder, f = work
    case = write_case(folder / "other.yaml", ice={**SMALL_ICE, "side_m": 0.3})
    out = folder / "out.nc"
    reject(capsys, folder, ["simulate", str(case), "--ice", str(f["ice"]), "-o", str(out)],
           "--ice", str(f["ice"]), "not made for case small", "ice.side_m: 0.4 in the file, 0.3 in the case",
           "--allow-other-ice")
    assert main(["simulate", str(case), "--ice", str(f["ice"]), "-o", str(out), "--allow-other-ice"]) == 0
    assert out.exists()


def test_simulate_ice_of_another_region_or_realization(capsys, work):
    folder, f = work
    channel = {**SMALL_ICE, "region": {"kind": "channel", "width_m": 3.0, "length_m": 6.0, "start_x_m": 2.0}}
    case = write_case(folder / "channel.yaml", ice=channel)
    argv = ["simulate", str(case), "--ice", str(f["ice"]), "-o", str(folder / "out.nc")]
    reject(capsys, folder, argv, "ice.region.kind: \"field\" in the file, \"channel\" in the case",
           "ice.region.width_m: unset in the file, 3.0 in the case")
    reject(capsys, folder, ["simulate", str(f["case"]), "--ice", str(f["ice"]), "--realization", "1",
                            "-o", str(folder / "out.nc")],
           "--ice", "realization 0 in the file, 1 in the case")


def test_simulate_open_water_ice_for_a_case_with_ice(capsys, work):
    folder, f = work
    argv = ["simulate", str(f["case"]), "--ice", str(f["ow_ice"]), "-o", str(folder / "out.nc")]
    reject(capsys, folder, argv, "--ice", "open water (ice: null) in the file, an ice section in the case")


def test_simulate_ice_needed_but_not_given(capsys, work):
    folder, f = work
    reject(capsys, folder, ["simulate", str(f["case"]), "-o", str(folder / "out.nc")],
           "--ice", "case small has ice")


@pytest.mark.parametrize("length_m,refused", [(7.571, True), (7.571 * 0.985, False)])
def test_simulate_a_box_hull(capsys, work, length_m, refused):
    """A closed box as ship.hull_mesh: C_B = V / (Lpp B T) = 1 made the Holtrop thrust
    deduction complex (the issue's TypeError mid-run); it is refused before the run. A box
    0.985 Lpp long (C_B = 0.985, C_P = 0.995) still runs, and ends in no
    complex number."""
    folder, f = work
    mesh = folder / "box.stl"
    write_stl_ascii(mesh, *box_mesh((0.0, -0.5465, 0.0), (length_m, 0.5465, 0.8)))
    case = write_case(folder / "box.yaml", ice=None, ship={"hull_mesh": str(mesh)})
    argv = ["simulate", str(case), "--ice", str(f["ow_ice"]), "-o", str(folder / "box.nc")]
    if refused:
        reject(capsys, folder, argv, "ship.hull_mesh", "block coefficient V / (Lpp B T) is 1.000",
               "allows C_P < 1 only, C_B < 0.99 (fitted on C_P 0.55 to 0.85)")
    else:
        assert main(argv) == 0
        assert np.isfinite(xr.load_dataset(folder / "box.nc")["x0"].values).all()


# --- -o of inject, simulate, metrics --------------------------------------------------------

def _verbs(f, out):
    return {"inject": ["inject", str(f["case"]), "-o", str(out)],
            "simulate": ["simulate", str(f["case"]), "--ice", str(f["ice"]), "-o", str(out)],
            "metrics": ["metrics", str(f["run"]), "-o", str(out)]}


@pytest.mark.parametrize("verb", ["inject", "simulate", "metrics"])
def test_output_is_a_directory(capsys, work, verb):
    folder, f = work
    out = folder / "results"
    out.mkdir()
    reject(capsys, folder, _verbs(f, out)[verb], "-o", str(out), "is a directory")


@pytest.mark.parametrize("verb", ["inject", "simulate", "metrics"])
def test_output_under_a_file(capsys, work, verb):
    folder, f = work
    out = f["case"] / "sub" / "out.nc"
    reject(capsys, folder, _verbs(f, out)[verb], "-o", str(out), "is not a folder")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only folder")
@pytest.mark.parametrize("verb", ["inject", "simulate", "metrics"])
def test_output_in_a_read_only_folder(capsys, work, verb):
    folder, f = work
    locked = folder / "locked"
    locked.mkdir(mode=0o555)
    out = locked / "new" / "out.nc"
    try:
        reject(capsys, folder, _verbs(f, out)[verb], "-o", str(out), "is not writable")
    finally:
        locked.chmod(0o755)


@pytest.mark.parametrize("verb,argv", [
    ("inject", lambda f: ["inject", str(f["case"]), "-o", str(f["case"])]),
    ("inject --study", lambda f: ["inject", "--study", str(f["study"]), "--case", "V2",
                                  "-o", str(f["study"])]),
    ("simulate case", lambda f: ["simulate", str(f["case"]), "--ice", str(f["ice"]), "-o", str(f["case"])]),
    ("simulate ice", lambda f: ["simulate", str(f["case"]), "--ice", str(f["ice"]), "-o", str(f["ice"])]),
    ("metrics run", lambda f: ["metrics", str(f["run"]), "-o", str(f["run"])]),
    ("metrics openwater", lambda f: ["metrics", str(f["run"]), "--openwater", str(f["ice"]),
                                     "-o", str(f["ice"])]),
])
def test_output_that_is_an_input(capsys, work, verb, argv):
    folder, f = work
    f["study"] = folder / "quick.yaml"
    f["study"].write_bytes((ROOT / "configs/quick.yaml").read_bytes())
    reject(capsys, folder, argv(f), "-o", "is also an input of this command")


def test_output_that_is_an_input_by_another_name(capsys, work):
    folder, f = work
    os.link(f["case"], folder / "linked.yaml")
    reject(capsys, folder, ["inject", str(f["case"]), "-o", str(folder / "linked.yaml")],
           "-o", "is also an input")
    reject(capsys, folder, ["inject", str(f["case"]), "-o", str(folder / "sub" / ".." / "case.yaml")],
           "-o", "is also an input")


def test_bad_output_is_found_before_a_bad_case(capsys, work):
    folder, f = work
    (folder / "results").mkdir()
    reject(capsys, folder, ["simulate", str(folder / "nope.yaml"), "-o", str(folder / "results")],
           "-o", "is a directory")


# --- metrics --------------------------------------------------------------------------------

def test_metrics_writes_what_the_workflow_writes(work):
    folder, f = work
    out = folder / "m" / "metrics.nc"
    assert main(["metrics", str(f["run"]), "--openwater", str(f["run"]), "-o", str(out)]) == 0
    assert out.exists()


@pytest.mark.parametrize("kind", BAD_NETCDF)
@pytest.mark.parametrize("option", ["RUN.nc", "--openwater"])
def test_metrics_input_unreadable(capsys, work, kind, option):
    folder, f = work
    bad = bad_netcdf(folder, kind, f["run"])
    argv = (["metrics", str(bad)] if option == "RUN.nc"
            else ["metrics", str(f["run"]), "--openwater", str(bad)])
    reject(capsys, folder, [*argv, "-o", str(folder / "m.nc")], option, str(bad), BAD_NETCDF[kind])


@pytest.mark.parametrize("option", ["RUN.nc", "--openwater"])
def test_metrics_of_an_ice_nc(capsys, work, option):
    folder, f = work
    argv = (["metrics", str(f["ice"])] if option == "RUN.nc"
            else ["metrics", str(f["run"]), "--openwater", str(f["ice"])])
    reject(capsys, folder, [*argv, "-o", str(folder / "m.nc")], option, "is not a run.nc",
           "it is an ice.nc")


# --- devices --------------------------------------------------------------------------------

@pytest.fixture
def no_gpu(monkeypatch):
    """This machine as one without a CUDA GPU, whatever it has."""
    import warp as wp

    cpu = [d for d in wp.get_devices() if d.is_cpu]
    monkeypatch.setattr(wp, "get_devices", lambda: cpu)


def test_device_cuda_without_a_gpu(capsys, work, no_gpu):
    folder, f = work
    argv = ["simulate", str(f["case"]), "--ice", str(f["ice"]), "-o", str(folder / "out.nc")]
    reject(capsys, folder, [*argv, "--device", "cuda:0"], "--device", "cuda:0", "available: cpu")
    reject(capsys, folder, ["warm-kernels", "--device", "cuda:0"], "--device", "available: cpu")
    case = write_case(folder / "cuda.yaml", dem={"device": "cuda"})
    reject(capsys, folder, ["simulate", str(case), "--ice", str(f["ice"]), "-o", str(folder / "out.nc")],
           "dem.device", "cuda: no such device", "available: cpu")


# --- a reader that leaves early -------------------------------------------------------------

def test_closed_stdout_is_no_traceback():
    """`python -m solver cases configs/quick.yaml | head -0`: the reader is gone before any line."""
    read, write = os.pipe()
    os.close(read)
    proc = subprocess.run([sys.executable, "-m", "solver", "cases", "configs/quick.yaml"], cwd=ROOT,
                          stdout=write, stderr=subprocess.PIPE, text=True, timeout=120)
    os.close(write)
    assert proc.stderr == ""
    assert proc.returncode == 1
