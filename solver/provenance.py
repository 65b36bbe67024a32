"""Where a result came from: versions, git revision, host, device, time."""

from __future__ import annotations

import datetime as _dt
import json
import platform
import subprocess
from importlib import metadata
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("brash-turn", "numpy", "xarray", "netCDF4", "pandas", "warp-lang", "snakemake",
            "jsonschema", "PyYAML", "threadpoolctl")


def git_revision() -> str:
    """HEAD's commit, with '-dirty' when tracked files differ from it; 'unknown' outside git."""
    try:
        rev = subprocess.run(["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True,
                             text=True, check=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain",
                                "--untracked-files=no"], capture_output=True, text=True,
                               timeout=10).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            pass
    return out


def provenance_attrs(device: str, wall_time_s: float) -> dict[str, str | float]:
    """NetCDF attributes, all prefixed `provenance_` (they differ between identical runs)."""
    return {
        "provenance_created_utc": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "provenance_git_revision": git_revision(),
        "provenance_versions": json.dumps(versions(), sort_keys=True),
        "provenance_host": platform.node(),
        "provenance_platform": platform.platform(),
        "provenance_device": device,
        "provenance_wall_time_s": round(float(wall_time_s), 3),
    }
