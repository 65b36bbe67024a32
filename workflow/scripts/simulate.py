"""Snakemake glue for `simulate`: the case and its ice.nc in, run.nc out."""

import contextlib
import sys

import xarray as xr

from solver.dem import DivergenceError
from solver.errors import CaseError
from solver.simulate import simulate_case

case = snakemake.params.case
error = None
with open(snakemake.log[0], "w") as log, contextlib.redirect_stdout(log), \
        contextlib.redirect_stderr(log):
    try:
        ice = xr.load_dataset(snakemake.input.ice) if case.get("ice") is not None else None
        ds = simulate_case(case, ice, snakemake.output[0], progress_stream=log)
        print(f"{snakemake.output[0]}: t = {float(ds.time[-1]):.1f} s simulated in "
              f"{ds.attrs['provenance_wall_time_s']:.1f} s (real-time factor "
              f"{ds.attrs['provenance_real_time_factor']:.2f}) on {ds.attrs['provenance_device']}")
    except (CaseError, DivergenceError) as err:
        error = f"error: case {snakemake.wildcards.case}: {err}"
        print(error)
if error:
    sys.exit(error)
