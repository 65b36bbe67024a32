"""Post-processing: per-case metrics (metrics.nc) and the study summary (summary.nc/.csv).

Reads only the files of earlier stages (run.nc, metrics.nc) and the case configs; no
Snakemake inside, so it runs from a notebook as well as from the workflow's scripts.
"""

from .collect import collect
from .intervals import ensemble_statistics, paired_difference, t_quantile, welch_difference
from .metrics import (
                      BatchMeans,
                      batch_means_sem,
                      case_metrics,
                      integrated_autocorrelation_time,
                      matching_open_water,
                      write_metrics,
)

__all__ = ["BatchMeans", "batch_means_sem", "case_metrics", "collect", "ensemble_statistics",
           "integrated_autocorrelation_time", "matching_open_water", "paired_difference",
           "t_quantile", "welch_difference", "write_metrics"]
