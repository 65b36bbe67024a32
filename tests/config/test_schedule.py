"""The jobs' work estimate (the workflow's priorities): it must rank the study's cases by
what they cost, which the fresh-clone study runs measured (docs/performance.md)."""

from solver.config import load_study
from solver.schedule import work_estimate


def test_the_paper_study_starts_its_longest_cases_first():
    """Measured on one CPU thread: the E cases (a 46-113 us contact step) and the V1 channel
    (thousands of jammed floes) take 10-30 min each, the R and S turns 4-8 min, the
    open-water turns seconds; the estimate must order them so."""
    cases = load_study("configs/paper.yaml").cases
    work = {cid: work_estimate(case) for cid, case in cases.items()}
    long = [c for c in work if c.startswith(("modulus-", "V1"))]
    turns = [c for c in work if c.startswith(("rudder-", "shape-"))]
    open_water = ["V2", "openwater-15deg", "openwater-25deg"]
    assert min(work[c] for c in long) > 10 * max(work[c] for c in turns)
    assert min(work[c] for c in turns) > 10 * max(work[c] for c in open_water)
    # stiffer floes, shorter steps: E 203 > 133 > 34 MPa
    assert work["modulus-203.335MPa-r0"] > work["modulus-133.556MPa-r0"] > work["modulus-33.889MPa-r0"]
