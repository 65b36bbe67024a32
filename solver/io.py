"""NetCDF files in and out. Output is atomic: written to a temporary name beside the target,
then renamed, so an interrupted run never leaves a half-written file that a workflow would
take as done. A command checks its output path and reads its inputs here first, so bad
paths stop it with a CaseError before any work starts."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr

from .errors import CaseError


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    encoding = {name: {"zlib": True, "complevel": 4}
                for name, var in ds.variables.items() if np.issubdtype(var.dtype, np.number)}
    try:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def check_output_path(path: str | Path, option: str, inputs: tuple[str | Path | None, ...] = ()) -> Path:
    """Refuse an output path before any work starts: a directory, a place that cannot be
    written, or one of the same command's `inputs` (writing it would destroy that input).
    Nothing is created here; write_netcdf makes the missing parent folders."""
    path = Path(path)
    if path.is_dir():
        raise CaseError(option, f"{path} is a directory; give a file name, e.g. {path / 'out.nc'}")
    for given in inputs:
        if given is not None and _same_file(path, Path(given)):
            raise CaseError(option, f"{path} is also an input of this command ({given}); "
                                    "give another output file")
    folder = path.parent
    while not folder.exists():   # the first existing folder above is where mkdir starts
        folder = folder.parent
    if not folder.is_dir():
        raise CaseError(option, f"{path}: {folder} is not a folder; give a path in a writable folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise CaseError(option, f"{path}: folder {folder} is not writable; give a path in a writable folder")
    return path


def _same_file(a: Path, b: Path) -> bool:
    if a.exists() and b.exists():
        return os.path.samefile(a, b)   # also through hard links
    return a.resolve() == b.resolve()


def read_netcdf(path: str | Path, option: str) -> xr.Dataset:
    """A NetCDF input loaded whole; a missing, truncated or non-NetCDF file is a CaseError
    naming `option` and the file."""
    path = Path(path)
    if not path.is_file():
        raise CaseError(option, f"{path}: {'is a directory' if path.is_dir() else 'no such file'}")
    try:
        return xr.load_dataset(path, engine="netcdf4")
    except (OSError, ValueError) as err:   # netCDF4's "NetCDF: HDF error" on a truncated file
        reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err).splitlines()[0]
        raise CaseError(option, f"{path}: not a readable NetCDF file ({reason})") from None
