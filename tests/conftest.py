"""Session fixtures shared across topics and the hook that marks their users slow; the helpers
are modules in tests/helpers/."""

from __future__ import annotations

from pathlib import Path

import pytest
import xarray as xr

from helpers.commands import ROOT, run_snakemake, run_solver


@pytest.fixture(scope="session")
def paper_fields(tmp_path_factory) -> dict[str, xr.Dataset]:
    """The paper config's V1 channel, the three S shapes and the R field, made once through
    the command line (as a user would)."""
    out = tmp_path_factory.mktemp("paper-fields")
    fields = {}
    for case in ("V1", "shape-circle", "shape-square", "shape-triangle", "rudder-35deg"):
        path = out / f"{case}.nc"
        case_id = case if case == "V1" else f"{case}-r0"     # realization 0 of three
        proc = run_solver("inject", "--study", "configs/paper.yaml", "--case", case_id,
                          "-o", str(path))
        assert proc.returncode == 0, proc.stderr
        fields[case] = xr.load_dataset(path)
    return fields


@pytest.fixture(scope="session")
def quick_study(tmp_path_factory) -> Path:
    """One run of the quick study, shared by every test that needs its outputs."""
    workdir = tmp_path_factory.mktemp("quick-study")
    proc = run_snakemake(workdir, ROOT / "configs" / "quick.yaml")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return workdir


# Each takes tens of seconds to minutes once per session, so under -m "not slow" any one of
# its users would pay for it: every test that uses one is slow.
SLOW_FIXTURES = ("paper_fields", "quick_study")


# Under pytest-xdist (`run.py test` runs `-n 2 --dist loadgroup`) each worker would make its
# own session fixtures: the users of each share one worker, so it is made once (a SLURM
# cluster and an apt-get of chromium must not run twice at once either). The first group a
# test's fixtures name is its group; every other test keeps its module together, so module
# fixtures are made once too.
SHARED_FIXTURE_GROUPS = {"quick_study": "study", "slurm_cluster": "study", "chromium": "study",
                         "paper_fields": "paper-fields"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        if any(name in item.fixturenames for name in SLOW_FIXTURES):
            item.add_marker(pytest.mark.slow)
        groups = [g for name, g in SHARED_FIXTURE_GROUPS.items() if name in item.fixturenames]
        item.add_marker(pytest.mark.xdist_group(groups[0] if groups else item.module.__name__))
