"""Snakemake glue for `collect`: every metrics.nc and the study config in, summary.nc,
summary.csv and summary-differences.csv out."""

import contextlib
from pathlib import Path

from solver.config import study_from_config
from solver.post.collect import collect

study = study_from_config(snakemake.params.study)
paths = {Path(p).parent.name: p for p in snakemake.input}
with open(snakemake.log[0], "w") as log, contextlib.redirect_stdout(log), \
        contextlib.redirect_stderr(log):
    collect(paths, study.cases, list(snakemake.params.swept), snakemake.output.nc,
            snakemake.output.csv, study=study, out_differences_csv=snakemake.output.differences)
    print(f"{snakemake.output.nc}, {snakemake.output.csv}, {snakemake.output.differences}: "
          f"{len(paths)} cases")
