"""Snakemake glue for `metrics`: run.nc, ice.nc (and the open-water twin's run.nc) in,
metrics.nc out."""

import contextlib

from solver.post.metrics import write_metrics

with open(snakemake.log[0], "w") as log, contextlib.redirect_stdout(log), \
        contextlib.redirect_stderr(log):
    write_metrics(snakemake.input.run, snakemake.input.get("openwater"), snakemake.output[0],
                  ice_path=snakemake.input.ice, ice_required=True)
    print(f"{snakemake.output[0]} written")
