"""Study configs: a base case, named cases and sweeps, expanded into full cases.

Every case is the base with overrides merged over it: mappings merge key by key, except a
mapping that states its `kind` (a region), which replaces the base's whole, since a channel
and a field share no keys; any other value, including null, replaces. Overrides are checked
at their own key path first, so an error names where it is written; the merged case is then
validated whole, filled with the schema's defaults, and checked for what a schema cannot
say (a channel needs a width, a floe must fit its region, the field must be one the packing
can reach, the DEM step must fit the coupling interval, ...).

A case with ice expands into `realizations` cases, one per ice field (<id>-r<k>, k = 0 ..
N-1, where N > 1). The injector seeds a field from the ice section and the realization alone,
so realization k of every case with the same ice section is the same field: the cases of a
sweep that leaves the ice alone are paired.
"""

from __future__ import annotations

import copy
import itertools
import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import CaseError
from ..ice.injector import check_seeded_lattice
from .schema import case_schema, load_yaml, partial_case_schema, study_schema, validate

# Unit suffixes of parameter names, longest first, used to spell sweep case ids.
_UNIT_SUFFIXES = ("_kg_m3", "_N_m", "_m_s", "_deg_s", "_MPa", "_deg", "_m2", "_Pa", "_m", "_s", "_N")


@dataclass
class Study:
    name: str
    realizations: int               # the study's own; sweeps and named cases may give theirs
    cases: dict[str, dict]          # case id (<id>-r<k> for realization k of N > 1) -> full case
    groups: dict[str, list[str]]    # "cases" (the named cases), then each sweep's name -> its case ids
    config: dict = field(repr=False)  # the study config as written, with defaults
    # a case of N > 1 ice fields (its id before -r<k>) -> its realizations' ids, in order
    ensembles: dict[str, list[str]] = field(default_factory=dict)


def merge(base: dict, *overrides: dict) -> dict:
    """Deep copy of `base` with each override merged over it in turn."""
    out = copy.deepcopy(base)
    for over in overrides:
        for key, value in over.items():
            if isinstance(value, dict) and isinstance(out.get(key), dict) and "kind" not in value:
                out[key] = merge(out[key], value)
            else:
                out[key] = copy.deepcopy(value)
    return out


def _nested(dotted: str, value) -> dict:
    out = value
    for key in reversed(dotted.split(".")):
        out = {key: out}
    return out


def _lookup(case: dict, dotted: str):
    node = case
    for key in dotted.split("."):
        node = node[key]
    return node


def _spell(value) -> str:
    text = f"{value:g}" if isinstance(value, float) else str(value)
    return re.sub(r"[^A-Za-z0-9_.+-]", "_", text)


def _unit(dotted: str) -> str:
    name = dotted.rsplit(".", 1)[-1]
    return next((s[1:] for s in _UNIT_SUFFIXES if name.endswith(s)), "")


def _fill(template: str, case: dict, where: str) -> str:
    def value(m):
        try:
            return _spell(_lookup(case, m.group(1)))
        except (KeyError, TypeError):
            raise CaseError(where, f"template names {m.group(1)!r}, which the case does not have") from None
    return re.sub(r"\{([A-Za-z0-9_.]+)\}", value, template)


def check_steps(case: dict) -> None:
    """The DEM step within the coupling interval, and the coupling interval within every
    interval counted in coupling intervals; a longer one would be clamped, not honoured."""
    ship_step = case["dem"]["ship_step_s"]
    time_step = case["dem"]["time_step_s"]
    if time_step is not None and time_step > ship_step:
        raise CaseError("dem.time_step_s", f"{time_step:g} is longer than the coupling interval; "
                        f"allowed range 0 < time_step_s <= dem.ship_step_s ({ship_step:g})")
    for section, key in (("output", "interval_s"), ("output", "snapshot_interval_s"),
                         ("flow", "update_interval_s")):
        if case[section][key] < ship_step:
            raise CaseError("dem.ship_step_s", f"{ship_step:g} is longer than {section}.{key} "
                            f"({case[section][key]:g}); allowed range 0 < ship_step_s <= "
                            f"{section}.{key}")


def check_case(case: dict, where: str = "") -> dict:
    """Checks beyond the schema; errors are prefixed with `where` (e.g. `cases.V1`)."""
    try:
        check_steps(case)
        if case.get("ice") is not None:
            check_seeded_lattice(case["ice"], case.get("realization", 0))   # check_ice and more
        if case["dem"].get("freeze_behind_stern_m") is not None and case["manoeuvre"]["mode"] != "tow":
            raise CaseError("dem.freeze_behind_stern_m", "allowed only with manoeuvre.mode: tow "
                            "(a straight course); null otherwise")
        if case["water"]["free_surface"] == "double_body" and not case["flow"]["hull_flow"]:
            raise CaseError("water.free_surface", "double_body needs flow.hull_flow: true; "
                            "allowed otherwise: flat")
    except CaseError as err:
        raise CaseError(f"{where}.{err.path}" if where else err.path, err.message) from None
    return case


def complete_case(case: dict, where: str = "") -> dict:
    """Validate a full case against the schema, fill defaults, run the extra checks."""
    validate(case, case_schema(), prefix=where, fill_defaults=True)
    return check_case(case, where)


def load_case(path: str | Path) -> dict:
    """A single case from its own YAML file (as `python -m solver` reads it)."""
    return complete_case(load_yaml(path))


def _check_override(override: dict, where: str) -> None:
    validate(override, partial_case_schema(), prefix=where)


def _check_sweep_value(dotted: str, index: int, value, where: str) -> None:
    """Validate one swept value; errors point at `where.dotted[index]`, or at `where.dotted`
    when the path itself is wrong (an unknown key)."""
    try:
        validate(_nested(dotted, value), partial_case_schema())
    except CaseError as err:
        if err.path.startswith(dotted):
            raise CaseError(f"{where}.{dotted}[{index}]{err.path[len(dotted):]}", err.message) from None
        raise CaseError(f"{where}.{dotted}", err.message) from None


def _realizations(case_id: str, case: dict, n: int, where: str) -> list[tuple[str, dict]]:
    """(id, override) of each realization of a case: N > 1 ice fields are <id>-r0 ..
    <id>-r<N-1> with `realization` 0 .. N-1; one (open water has one) keeps the id."""
    if n == 1 or case.get("ice") is None:
        return [(case_id, {})]
    if "realization" in case:
        raise CaseError(f"{where}.realization", f"set by realizations ({n}) here; give one or "
                        "the other (realization: an index with realizations: 1)")
    return [(f"{case_id}-r{k}", {"realization": k}) for k in range(n)]


def expand(config: dict, ensembles: dict | None = None) -> tuple[dict[str, dict], dict[str, list[str]]]:
    """All cases of a validated study config, by id, in the order written (a case's
    realizations in turn), and the ids each part of the study made: "cases" for the named
    cases, then each sweep by its name (the `base` case that a study of neither makes is in
    no group). Named cases and sweeps take the study's `realizations` unless they give their
    own. `ensembles`, where given, gets each case of several realizations: its id -> theirs."""
    base = config["base"]
    study_n = config.get("realizations", 1)
    cases: dict[str, dict] = {}
    groups: dict[str, list[str]] = {}

    def add(case_id: str, overrides: list[dict], where: str, label: str | None = None,
            group: str | None = None, n_realizations: int = 1):
        merged = merge(base, *overrides)
        members = _realizations(case_id, merged, n_realizations, where)
        if len(members) > 1 and ensembles is not None:
            ensembles[case_id] = [member_id for member_id, _ in members]
        for member_id, realization in members:
            if member_id in cases:
                raise CaseError(where, f"case id {member_id!r} is used twice; case ids must be unique")
            case = merge(merged, {"id": member_id}, realization)
            if label is not None:
                case["reference_case"] = label
            cases[member_id] = complete_case(case, where)
            if group is not None:
                groups.setdefault(group, []).append(member_id)

    for case_id, written in (config.get("cases") or {}).items():
        # `realizations` stands beside the case's keys: a count of cases, not a case key.
        override = {k: v for k, v in written.items() if k != "realizations"}
        _check_override(override, f"cases.{case_id}")
        add(case_id, [override], f"cases.{case_id}", group="cases",
            n_realizations=written.get("realizations", study_n))

    for name, sweep in (config.get("sweeps") or {}).items():
        where = f"sweeps.{name}"
        overrides = sweep.get("overrides") or {}
        _check_override(overrides, f"{where}.overrides")
        params = sweep["parameters"]
        for dotted, values in params.items():
            for i, value in enumerate(values):
                _check_sweep_value(dotted, i, value, f"{where}.parameters")
        for combo in itertools.product(*params.values()):
            point = {}
            for dotted, value in zip(params, combo):
                point = merge(point, _nested(dotted, value))
            case = merge(base, overrides, point)
            if "id" in sweep:
                case_id = _fill(sweep["id"], case, f"{where}.id")
            else:
                case_id = "-".join([name] + [_spell(v) + _unit(d) for d, v in zip(params, combo)])
            label = _fill(sweep["reference_case"], case, f"{where}.reference_case") \
                if "reference_case" in sweep else None
            add(case_id, [overrides, point], f"{where} (case {case_id})", label, group=name,
                n_realizations=sweep.get("realizations", study_n))

    if not cases:
        add("base", [], "base", n_realizations=study_n)
    return cases, groups


def study_from_config(config: dict) -> Study:
    """Validate and expand a study config given as a mapping (e.g. Snakemake's `config`)."""
    config = copy.deepcopy(config)
    validate(config, study_schema())
    # Study-level defaults only; cases get theirs when expanded.
    for key in ("realizations", "batch_realizations"):
        config.setdefault(key, study_schema()["properties"][key]["default"])
    ensembles: dict[str, list[str]] = {}
    cases, groups = expand(config, ensembles)
    return Study(name=config["study"], realizations=config["realizations"], cases=cases,
                 groups=groups, config=config, ensembles=ensembles)


def load_study(path: str | Path) -> Study:
    """Read, validate and expand a study config file."""
    return study_from_config(load_yaml(path))
