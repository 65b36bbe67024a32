"""Cases built through the real config path (solver.config), over a small square field."""

from __future__ import annotations

from solver.config import complete_case, merge

FIELD = {"kind": "field", "x_min_m": -6.0, "x_max_m": 6.0, "y_min_m": -5.0, "y_max_m": 5.0}
PATCH = {"x_min_m": -4.5, "x_max_m": 4.5, "y_min_m": -1.0, "y_max_m": 1.0}
CHANNEL = {"kind": "channel", "width_m": 1.0, "length_m": 3.0, "start_x_m": 4.0}


def make_case(**ice) -> dict:
    """A full, validated case whose ice section is the given keys over a 10 % square field."""
    base = {"shape": "square", "side_m": 0.4, "thickness_m": 0.05, "concentration": 0.1,
            "region": FIELD, "ice_free_patch": PATCH}
    return complete_case({"id": "test", "ice": merge(base, ice)})
