# The study config, validated against the library's schema (solver/config/config.schema.yaml)
# and expanded into cases: solver.config does the work.
import json
import math
import os
import re
import shutil
import sys

from solver.config import study_from_config
from solver.errors import CaseError

try:
    STUDY = study_from_config(config)
except CaseError as err:
    sys.exit(f"error: config: {err}")

STUDY_NAME = STUDY.name
CASES = STUDY.cases


wildcard_constraints:
    study=STUDY_NAME,
    case="|".join(map(re.escape, CASES)),


def case_dir(case_id):
    return f"results/{STUDY_NAME}/{case_id}"


def ice_files():
    return [f"{case_dir(c)}/ice.nc" for c in CASES]


def canonical(value):
    """Keys sorted at every level: Snakemake compares params as text, and the order keys
    are written in a config must not rerun anything."""
    return json.loads(json.dumps(value, sort_keys=True))


def ice_params(wildcards):
    """Exactly what the injector reads, so only a change to it reruns `inject`."""
    case = CASES[wildcards.case]
    return canonical({"id": case["id"], "realization": case["realization"], "ice": case["ice"]})


def run_params_of(case_id):
    """The whole case but its free text: any physics change reruns `simulate`."""
    case = dict(CASES[case_id])
    case.pop("description", None)
    return canonical(case)


def run_params(wildcards):
    return run_params_of(wildcards.case)


def batch_priority(case_ids):
    """Longest jobs first (solver/schedule.py), so no core idles at the end: log-scaled to
    0-100, as Snakemake's scheduler weighs priorities in a linear programme; a job of
    several cases (a batch) by their work together."""
    from solver.schedule import work_estimate

    return round(10 * math.log10(1.0 + sum(work_estimate(CASES[c]) for c in case_ids)))


def work_priority(wildcards):
    return batch_priority([wildcards.case])


def openwater_run(wildcards):
    """The matching open-water run for the speed loss, when the study has one."""
    from solver.post.metrics import matching_open_water

    twin = matching_open_water(wildcards.case, CASES)
    return {"openwater": f"{case_dir(twin)}/run.nc"} if twin and twin != wildcards.case else {}


# The reference study's figures, which the report compares with: part of the workflow's
# source, so found beside the Snakefile whatever the working directory.
PUBLISHED_FIGURES = os.path.join(workflow.basedir, "data", "reference", "published.yaml")


SWEPT = sorted(
    {p for sweep in (config.get("sweeps") or {}).values() for p in (sweep.get("parameters") or {})}
)


# Where there is an NVIDIA GPU, each simulate job takes it whole ("gpu" resource 1, and the
# profiles offer 1): jobs run one at a time on it. Without one, simulate jobs run side by
# side on the CPU cores.
GPU_PER_SIMULATE = 1 if shutil.which("nvidia-smi") else 0


def batched_ensembles():
    """The cases whose realizations run as one simulate job (study key batch_realizations:
    auto batches them where the simulate jobs have a GPU): base id -> realization ids (an
    expanded study's realizations are one case's, as simulate_batch checks)."""
    mode = STUDY.config["batch_realizations"]
    if mode == "never" or (mode == "auto" and not GPU_PER_SIMULATE):
        return {}
    return dict(STUDY.ensembles)


BATCHES = batched_ensembles()


def batch_rule_names(base_ids):
    """simulate_batch_<base id as a name>, made unique where two ids spell the same name."""
    names = {}
    for base_id in base_ids:
        name = "simulate_batch_" + re.sub(r"[^A-Za-z0-9_]", "_", base_id)
        while name in names.values():
            name += "_"
        names[base_id] = name
    return names


BATCH_RULE_NAMES = batch_rule_names(BATCHES)
SIMULATED_ALONE = [c for c in CASES if not any(c in m for m in BATCHES.values())]
