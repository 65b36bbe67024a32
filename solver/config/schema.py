"""JSON-Schema validation of study and case configs, with one-line errors.

The schema is package data, `config.schema.yaml` beside this module: the single source, which
the workflow validates against through this module too. `$defs/case` is the schema of one
case. Errors name the key's full path and, for ranges, types and choices, what is allowed.
"""

from __future__ import annotations

import copy
import functools
import math
from numbers import Number
from pathlib import Path

import yaml
from jsonschema import Draft202012Validator, validators
from jsonschema.exceptions import best_match

from ..errors import CaseError

SCHEMA_PATH = Path(__file__).resolve().parent / "config.schema.yaml"
# libyaml's parser where PyYAML has it (the same Python constructor, so the same values):
# the schema and the paper study parse in 0.1 s instead of 0.9 s, and every Snakemake job
# on a cluster parses them again
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml(path: str | Path) -> dict:
    """Read a YAML file; a missing file or bad syntax is a one-line CaseError."""
    try:
        with open(path) as f:
            data = yaml.load(f, Loader=SAFE_LOADER)
    except FileNotFoundError:
        raise CaseError("", f"{path}: no such file") from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark else ""
        raise CaseError("", f"{path}: not valid YAML{where}: "
                        f"{getattr(err, 'problem', None) or err}") from None
    if not isinstance(data, dict):
        raise CaseError("", f"{path}: expected a mapping of keys at the top level")
    return data


@functools.cache
def study_schema() -> dict:
    with open(SCHEMA_PATH) as f:
        return yaml.load(f, Loader=SAFE_LOADER)


def case_schema() -> dict:
    """The schema of one full case."""
    return {"$ref": "#/$defs/case", "$defs": study_schema()["$defs"]}


def _strip(node, keys):
    if isinstance(node, dict):
        return {k: _strip(v, keys) for k, v in node.items() if k not in keys}
    if isinstance(node, list):
        return [_strip(v, keys) for v in node]
    return node


def partial_case_schema() -> dict:
    """Case schema with nothing required and no defaults: for overrides of the base."""
    return _strip(case_schema(), {"required", "default"})


def _with_defaults(cls):
    """A validator class that fills `default`s of missing object properties while validating."""
    check_properties = cls.VALIDATORS["properties"]

    def properties(validator, props, instance, schema):
        if isinstance(instance, dict):
            for key, sub in props.items():
                if "default" in sub and key not in instance:
                    instance[key] = copy.deepcopy(sub["default"])
        yield from check_properties(validator, props, instance, schema)

    return validators.extend(cls, {"properties": properties})


def _is_finite_number(checker, instance) -> bool:
    """JSON Schema's `number`, less NaN and +-inf (range checks never fail on NaN) and
    integers too large for a float: every numeric key of the schema is checked here."""
    if isinstance(instance, bool) or not isinstance(instance, Number):
        return False
    try:
        return math.isfinite(instance)
    except OverflowError:
        return False


def _finite(cls):
    checker = cls.TYPE_CHECKER.redefine("number", _is_finite_number)
    checker = checker.redefine("integer", lambda c, x: _is_finite_number(c, x) and
                               cls.TYPE_CHECKER.is_type(x, "integer"))
    return validators.extend(cls, type_checker=checker)


_Validator = _finite(Draft202012Validator)
_FillingValidator = _with_defaults(_Validator)


def _is_non_finite(value) -> bool:
    return isinstance(value, Number) and not isinstance(value, bool) and \
        not _is_finite_number(None, value)


def _path(prefix: str, parts) -> str:
    out = prefix
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def _range(sch: dict, name: str) -> str:
    """The allowed range a schema node states, e.g. `0 < thickness_m <= 20`, or ""."""
    lo = (f"{sch['minimum']:g} <= " if "minimum" in sch else
          f"{sch['exclusiveMinimum']:g} < " if "exclusiveMinimum" in sch else "")
    hi = (f" <= {sch['maximum']:g}" if "maximum" in sch else
          f" < {sch['exclusiveMaximum']:g}" if "exclusiveMaximum" in sch else "")
    return f"{lo}{name}{hi}" if lo or hi else ""


def _describe(error) -> str:
    """A one-line description of a jsonschema error, saying what is allowed."""
    sch, kind, value = error.schema, error.validator, error.instance
    name = str(error.path[-1]) if error.path else "value"
    if kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        return f"{value!r} is out of range; allowed range {_range(sch, name)}"
    if kind in ("type", "anyOf") and _is_non_finite(value):
        allowed = _range(sch, name)
        shown = f"{value:g}" if isinstance(value, float) else f"an integer of {len(str(abs(value)))} digits"
        return f"{shown}: must be a finite number" + (f"; allowed range {allowed}" if allowed else "")
    if kind == "additionalProperties":
        extra = sorted(set(value) - set(sch.get("properties", {})))
        allowed = ", ".join(sch.get("properties", {})) or "none"
        return f"unknown key {', '.join(map(repr, extra))}; allowed keys: {allowed}"
    if kind == "type":
        want = sch["type"] if isinstance(sch["type"], list) else [sch["type"]]
        return f"{value!r} has the wrong type; expected {' or '.join(want)}"
    if kind == "enum":
        return f"{value!r} is not allowed; allowed values: {', '.join(map(str, sch['enum']))}"
    if kind == "required":
        missing = [k for k in sch["required"] if k not in value]
        return f"missing required key {', '.join(map(repr, missing))}"
    if kind == "pattern":
        return f"{value!r} is not allowed; names use letters, digits and _ . + - (pattern {sch['pattern']})"
    return error.message


def validate(instance: dict, schema: dict, prefix: str = "", fill_defaults: bool = False) -> dict:
    """Validate `instance` (filled with defaults in place if asked) or raise a CaseError
    for the first error, in document order."""
    cls = _FillingValidator if fill_defaults else _Validator
    error = best_match(cls(schema).iter_errors(instance))
    if error is not None:
        raise CaseError(_path(prefix, error.absolute_path), _describe(error))
    return instance
