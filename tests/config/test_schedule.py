"""The jobs' work estimate (the workflow's priorities): it must rank the study's cases by
what they cost, which the fresh-clone study run of c567bea measured (docs/performance.md)."""

import itertools

from solver.config import load_study
from solver.schedule import work_estimate

# Wall time of each case's simulate job, one CPU thread, the range over its realizations
# (s): the study run of c567bea, docs/performance.md "Per case".
MEASURED_S = {
    "V1": (1399, 1445), "modulus-203.335MPa": (215, 231), "modulus-133.556MPa": (204, 206),
    "modulus-33.889MPa": (128, 161), "rudder-15deg": (108, 127), "rudder-25deg": (87, 90),
    "rudder-35deg": (76, 81), "zigzag-10deg": (39, 44), "zigzag-20deg": (43, 50),
    "shape-circle": (44, 48), "shape-square": (54, 71), "shape-triangle": (50, 64),
    "V2": (3, 5), "openwater-15deg": (3, 5), "openwater-25deg": (3, 5),
}
# A case whose fastest realization took more than this factor times another's slowest must
# be ranked above it (one case's realizations ranged up to 1.3 apart: shape-square).
CLEARLY_APART = 1.5


def test_the_estimate_orders_the_paper_cases_as_the_study_run_measured_them():
    """Every pair of cases measured clearly apart is ordered so: V1 (28 367
    jammed floes) first, the stiff E fields (short contact steps for the floes at the hull)
    before the turns, the open-water turns last."""
    cases = load_study("configs/paper.yaml").cases
    work = {cid: work_estimate(cases[f"{cid}-r0"] if f"{cid}-r0" in cases else cases[cid])
            for cid in MEASURED_S}
    wrong = [(a, b) for a, b in itertools.permutations(MEASURED_S, 2)
             if MEASURED_S[a][0] > CLEARLY_APART * MEASURED_S[b][1] and not work[a] > work[b]]
    assert not wrong, f"ranked against the measured times: {wrong}; estimates {work}"
    # stiffer floes, shorter contact steps: E 203 > 133 > 34 MPa (as measured)
    assert work["modulus-203.335MPa"] > work["modulus-133.556MPa"] > work["modulus-33.889MPa"]


def test_the_old_estimate_would_have_failed():
    """The check can fail: the estimate before multirate counted every floe near the hull on
    the contact step, which put the E fields (2-3e8 floe-steps) above V1 (1.3e8)."""
    cases = load_study("configs/paper.yaml").cases
    v1, e203 = cases["V1-r0"], cases["modulus-203.335MPa-r0"]
    for case in (v1, e203):
        case["dem"]["multirate"] = False
    assert work_estimate(e203) > work_estimate(v1)
