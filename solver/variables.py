"""Names, units and long names of the variables the files carry, read from
solver/variables.yaml: one table per file, each `name -> (units, long_name)` in the order
the file writes them."""

from __future__ import annotations

from pathlib import Path

import yaml

_TABLES = yaml.safe_load((Path(__file__).with_name("variables.yaml")).read_text())


def _table(section: str) -> dict[str, tuple[str, str]]:
    return {name: (units, long_name) for name, (units, long_name) in _TABLES[section].items()}


RUN_SERIES = _table("run_series")        # run.nc's time histories (solver.simulate)
METRICS = _table("metrics")              # metrics.nc (solver.post.metrics), the summary's columns
SUMMARY_FSICR = _table("summary_fsicr")  # the summary's FSICR values on `case` (solver.post.collect)
# The hull zones of run.nc's zone coordinate, in its order (solver.dem.body_contact.hull_zone)
ZONES = ("bow_port", "bow_starboard", "midship_port", "midship_starboard", "stern_port",
         "stern_starboard")
