"""Snakemake glue for `report`: the summary, every case's files and the published figures
in, the HTML out."""

import contextlib
from pathlib import Path

from solver.report import render_report

files = {}
for kind in ("runs", "ice", "metrics"):
    for p in snakemake.input[kind]:
        files.setdefault(Path(p).parent.name, {})[{"runs": "run"}.get(kind, kind)] = p
with open(snakemake.log[0], "w") as log, contextlib.redirect_stdout(log), \
        contextlib.redirect_stderr(log):
    render_report(snakemake.input.summary, files, snakemake.output[0], snakemake.input.published)
    print(f"{snakemake.output[0]} written")
