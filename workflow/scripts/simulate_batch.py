"""Snakemake glue for a batch of `simulate`: a case's realizations (their cases and ice.nc)
in, each one's run.nc out, from one process stepping their fields together."""

import contextlib
import sys

import xarray as xr

from solver.dem import DivergenceError
from solver.errors import CaseError
from solver.simulate import simulate_batch

cases = snakemake.params.cases
error = None
with open(snakemake.log[0], "w") as log, contextlib.redirect_stdout(log), \
        contextlib.redirect_stderr(log):
    try:
        ices = [xr.load_dataset(path) for path in snakemake.input.ice]
        runs = simulate_batch(cases, ices, list(snakemake.output), progress_stream=log)
        for path, ds in zip(snakemake.output, runs):
            print(f"{path}: t = {float(ds.time[-1]):.1f} s simulated, the batch of {len(runs)} "
                  f"in {ds.attrs['provenance_wall_time_s']:.1f} s on {ds.attrs['provenance_device']}")
    except (CaseError, DivergenceError, ValueError) as err:
        error = f"error: cases {cases[0]['id']} .. {cases[-1]['id']}: {err}"
        print(error)
if error:
    sys.exit(error)
