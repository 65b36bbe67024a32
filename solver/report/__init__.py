"""The study's HTML report: it formats summary.nc and draws from the per-case files.

It computes no physics and does not read the study config: what it shows of the study is
what `solver.post.collect` wrote into the summary. Templates, CSS and the model-limits text
are package data beside it.
"""

from .report import render_report

__all__ = ["render_report"]
