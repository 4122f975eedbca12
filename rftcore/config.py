"""Workflow configuration: validation against the JSON schema, defaults, and grids.

The schema (``workflow/schemas/config.schema.yaml``) is the single statement
of every key, its default and its range; :func:`validate_config` applies it
with messages that name the key, its value and the allowed range, then adds
the checks a schema cannot express (finite numbers, increasing grids, grid
sizes).  Integer keys take integers only: ``5.0`` is rejected where the
schema says integer (JSON Schema alone would accept it).
"""

from __future__ import annotations

import copy
import difflib
import math
from pathlib import Path

import numpy as np
import yaml

#: Sweep study (config section) -> the wheel design it sweeps.
STUDY_DESIGNS = {
    "four_spoke": "four-spoke",
    "length_study": "four-spoke",
    "mass_study": "four-spoke",
    "superball": "superball",
    "triangle_wheel": "triangle",
}


class ConfigError(ValueError):
    """An invalid configuration; the message lists every problem, one per line."""


# libyaml's parser where PyYAML was built with it: the same objects (the constructor and resolver are PyYAML's
# own either way), 8x faster on the 1200-line schema that every validation and every workflow job reads.
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml(path) -> dict:
    with open(path) as fh:
        data = yaml.load(fh, Loader=_SAFE_LOADER)
    return {} if data is None else data


def config_key(path) -> str:
    """A config path as messages name it: keys dotted, list entries by index (``wheel_sweeps.sweeps[0].wheel``)."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "<config>"


def _range_text(schema: dict) -> str:
    lo = schema.get("minimum", schema.get("exclusiveMinimum"))
    hi = schema.get("maximum", schema.get("exclusiveMaximum"))
    left = "(" if "exclusiveMinimum" in schema or lo is None else "["
    right = ")" if "exclusiveMaximum" in schema or hi is None else "]"
    return f"{left}{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}{right}"


def _explain(error) -> str:
    """One line naming the key, its value and what is allowed."""
    key = config_key(error.absolute_path)
    v, val = error.validator, error.validator_value
    if v == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        extra = [k for k in error.instance if k not in allowed]
        lines = []
        for k in extra:
            hint = difflib.get_close_matches(k, allowed, n=1)
            where = f"{key}.{k}" if error.absolute_path else k
            lines.append(
                f"{where}: unknown key{f' (did you mean {hint[0]!r}?)' if hint else ''}; "
                f"allowed keys: {', '.join(allowed)}"
            )
        return "\n".join(lines)
    if v == "required":
        missing = [k for k in val if k not in error.instance]
        return "\n".join(f"{key + '.' if error.absolute_path else ''}{k}: missing required key" for k in missing)
    desc = error.schema.get("description", "")
    value = f"{key} = {error.instance!r}"
    if v in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        return f"{value}: must be in {_range_text(error.schema)}" + (f" ({desc})" if desc else "")
    if v == "type":
        types = val if isinstance(val, list) else [val]
        # a section (with properties) is a mapping of keys; a grid's mapping form is {start, stop, step}
        mapping = "a mapping of keys" if "properties" in error.schema else "a mapping {start, stop, step}"
        kinds = {
            "number": "a number",
            "integer": "an integer",
            "array": "a list",
            "object": mapping,
            "string": "a string",
            "boolean": "true/false",
        }
        return f"{value}: must be {' or '.join(kinds.get(t, t) for t in types)}" + (f" ({desc})" if desc else "")
    if v == "enum":
        return f"{value}: must be one of {val}"
    if v == "pattern":
        return f"{value}: must match {val!r}" + (f" ({desc})" if desc else "")
    if v in ("minItems", "maxItems"):
        return f"{value}: must have {'at least' if v == 'minItems' else 'at most'} {val} item(s)"
    if v == "multipleOf":
        return f"{value}: must be a multiple of {val}"
    return f"{value}: {error.message}"


def _fill_defaults(config: dict, schema: dict, root: dict):
    """Insert schema defaults into ``config`` (recursively, for mappings and for the mappings a list holds)."""
    for name, sub in schema.get("properties", {}).items():
        sub = _resolve(sub, root)
        if name not in config and "default" in sub:
            config[name] = copy.deepcopy(sub["default"])
        value = config.get(name)
        if isinstance(value, dict) and "properties" in sub:
            _fill_defaults(value, sub, root)
        items = _resolve(sub["items"], root) if isinstance(value, list) and isinstance(sub.get("items"), dict) else {}
        if "properties" in items:
            for entry in value:
                if isinstance(entry, dict):
                    _fill_defaults(entry, items, root)


def _resolve(schema: dict, root: dict) -> dict:
    """Merge a $ref target under the keys written beside it (which win)."""
    ref = schema.get("$ref")
    if not ref:
        return schema
    target = root
    for part in ref.lstrip("#/").split("/"):
        target = target[part]
    merged = dict(_resolve(target, root))
    merged.update({k: v for k, v in schema.items() if k != "$ref"})
    return merged


def _schema_at(root: dict, path) -> dict:
    """The (resolved) schema of the value at ``path``; {} where the schema says nothing."""
    node, parent = _resolve(root, root), {}
    for part in path:
        parent = node
        if isinstance(part, int):
            node = node.get("items", {})
        else:
            props = node.get("properties")
            if props is None and isinstance(node.get("then"), dict):  # a grid's {start, stop, step} form
                props = _resolve(node["then"], root).get("properties")
            node = (props or {}).get(part, {})
        node = _resolve(node, root)
    if path and path[-1] in ("start", "stop") and "items" in parent:
        return parent["items"]  # a grid's ends obey its values' range
    return node


def _non_finite(value, path, problems, root=None):
    if isinstance(value, dict):
        for k, v in value.items():
            _non_finite(v, path + [k], problems, root)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _non_finite(v, path + [i], problems, root)
    elif isinstance(value, float) and not math.isfinite(value):
        sub = _schema_at(root, path) if root is not None else {}
        bounded = any(k in sub for k in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"))
        problems.append(
            f"{config_key(path)} = {value!r}: must be a finite number" + (f" in {_range_text(sub)}" if bounded else "")
        )


def grid(spec) -> np.ndarray:
    """Values of a grid: a number, a list, or {start, stop, step} (inclusive, like MATLAB start:step:stop)."""
    if isinstance(spec, dict):
        start, stop, step = float(spec["start"]), float(spec["stop"]), float(spec["step"])
        count = int(math.floor((stop - start) / step + 1e-9)) + 1
        # rounding keeps 3 + 0.2 k at the decimal value a user typed
        return np.round(start + step * np.arange(count), 12)
    return np.atleast_1d(np.asarray(spec, dtype=float))


MAX_GRID_VALUES = 1_000_000  # values of one grid
MAX_STUDY_POINTS = 10_000_000  # points of one sweep study (the product of its grids)


def grid_size(spec) -> int | None:
    """Number of values of a grid without building it; None where it is not a (finite) grid."""
    if isinstance(spec, dict):
        try:
            start, stop, step = (float(spec[k]) for k in ("start", "stop", "step"))
        except (KeyError, TypeError, ValueError):
            return None
        if not all(map(math.isfinite, (start, stop, step))) or step <= 0 or stop < start:
            return None
        return int(math.floor((stop - start) / step + 1e-9)) + 1
    if isinstance(spec, list):
        return len(spec)
    return None


def _grid_problems(value, path, problems):
    if isinstance(value, dict) and {"start", "stop", "step"} <= set(value):
        if value["stop"] < value["start"]:
            problems.append(f"{config_key(path)} = {value!r}: stop must be >= start")
        elif (grid_size(value) or 0) > MAX_GRID_VALUES:
            problems.append(
                f"{config_key(path)} = {value!r}: gives {grid_size(value)} values; a grid has at most "
                f"{MAX_GRID_VALUES} values"
            )
    elif isinstance(value, list) and len(value) > 1 and all(isinstance(v, (int, float)) for v in value):
        if any(b <= a for a, b in zip(value[:-1], value[1:])):
            problems.append(f"{config_key(path)} = {value!r}: grid values must be strictly increasing")


GRID_KEYS = {
    "bend_angle_deg",
    "slip",
    "omega",
    "length",
    "mass",
    "chi",
    "radius",
    "height",
    "beta_deg",
    "gamma_deg",
    "gamma_extended_deg",
    "vertex_depth_fraction",
    "depth_fraction",
    "zeta_factor",
    "probabilities",
}


def _step_grid_bounds(config: dict, schema: dict, root: dict, path, problems):
    """Check start and stop of {start, stop, step} grids against the ranges of the list form's items."""
    for name, sub in _resolve(schema, root).get("properties", {}).items():
        if name not in config:
            continue
        sub = _resolve(sub, root)
        value = config[name]
        if isinstance(value, dict) and {"start", "stop", "step"} <= set(value) and "items" in sub:
            items = sub["items"]
            for end in ("start", "stop"):
                x = value[end]
                lo_ok = ("minimum" not in items or x >= items["minimum"]) and (
                    "exclusiveMinimum" not in items or x > items["exclusiveMinimum"]
                )
                hi_ok = ("maximum" not in items or x <= items["maximum"]) and (
                    "exclusiveMaximum" not in items or x < items["exclusiveMaximum"]
                )
                if not (lo_ok and hi_ok):
                    problems.append(
                        f"{config_key(path + [name, end])} = {x!r}: must be in {_range_text(items)}"
                        + (f" ({sub['description']})" if sub.get("description") else "")
                    )
        elif isinstance(value, dict) and "properties" in sub:
            _step_grid_bounds(value, sub, root, path + [name], problems)


#: Lists of named entries, whose names become file names (unique within the list).
NAMED_ENTRIES = {"slip_curves": ("designs",), "convergence": ("wheels",), "wheel_sweeps": ("sweeps",)}


def _semantic_problems(config: dict, schema: dict) -> list[str]:
    problems: list[str] = []
    _non_finite(config, [], problems, schema)
    _step_grid_bounds(config, schema, schema, [], problems)
    for section, body in config.items():
        if not isinstance(body, dict):
            continue
        for key, value in body.items():
            if key in GRID_KEYS:
                _grid_problems(value, [section, key], problems)
        if section in STUDY_DESIGNS:
            sizes = [grid_size(v) for k, v in body.items() if k in GRID_KEYS and isinstance(v, (list, dict))]
            if None not in sizes and math.prod(sizes) > MAX_STUDY_POINTS:
                problems.append(
                    f"{section}: {math.prod(sizes)} points (the product of its grids' sizes "
                    f"{' x '.join(map(str, sizes))}); a study has at most {MAX_STUDY_POINTS} points"
                )
        if section == "solver" and isinstance(body.get("crossings"), list) and len(body["crossings"]) == 2:
            u, v = body["crossings"]
            if isinstance(u, int) and isinstance(v, int) and not u < v:
                problems.append(f"solver.crossings = {body['crossings']!r}: must be [U, V] with U < V")
        if "validity_deg" in body and isinstance(body["validity_deg"], list) and len(body["validity_deg"]) == 2:
            lo, hi = body["validity_deg"]
            if isinstance(lo, (int, float)) and isinstance(hi, (int, float)) and not lo < hi:
                problems.append(
                    f"{section}.validity_deg = {body['validity_deg']!r}: must be [low, high] with low < high"
                )
        if section == "convergence":
            problems += _convergence_problems(body, config, schema)
        if section == "uncertainty" and not {0.16, 0.5, 0.84} <= set(body.get("probabilities", [0.16, 0.5, 0.84])):
            problems.append(
                f"uncertainty.probabilities = {body['probabilities']!r}: must include 0.16, 0.5 and 0.84 (the "
                "nominal sand and the 68% band's edges; 0.025 and 0.975 add the 95% band)"
            )
        if section == "wheel_sweeps":
            for i, entry in enumerate(body.get("sweeps", [])):
                if not isinstance(entry, dict):
                    continue
                if entry.get("model", "rft2d") == "rft3d":
                    if entry.get("periods", "auto") != "auto":
                        problems.append(
                            f"{config_key((section, 'sweeps', i, 'periods'))} = {entry['periods']!r}: applies to "
                            "model rft2d only (the 3D law averages whole tread periods; drop it)"
                        )
                    continue
                for key in ("slip_angle_deg", "plate_thickness"):
                    if key in entry:
                        problems.append(
                            f"{config_key((section, 'sweeps', i, key))} = {entry[key]!r}: applies to model rft3d "
                            "only (give model: rft3d, or drop it)"
                        )
        for key in NAMED_ENTRIES.get(section, ()):
            names = [e.get("name") for e in body.get(key, []) if isinstance(e, dict)]
            repeated = sorted({n for n in names if names.count(n) > 1})
            if repeated:
                problems.append(f"{section}.{key}: names {repeated} repeat: each entry's name is its files' stem")
    return problems


def _convergence_problems(body: dict, config: dict, schema: dict) -> list[str]:
    """The convergence study's sweeps must hold the thesis' settings, its Table 2.1 length the length study's."""
    defaults = {k: v.get("default") for k, v in schema["properties"]["convergence"]["properties"].items()}
    get = lambda key: body.get(key, defaults[key])  # noqa: E731
    problems = []
    if get("thesis_segments") not in get("segments_per_bar"):
        problems.append(
            f"convergence.segments_per_bar = {get('segments_per_bar')!r}: must hold thesis_segments = "
            f"{get('thesis_segments')!r} (the errors at the thesis' settings are read there)"
        )
    if not any(math.isclose(r, get("thesis_rtol"), rel_tol=1e-9) for r in get("rtol")):
        problems.append(f"convergence.rtol = {get('rtol')!r}: must hold thesis_rtol = {get('thesis_rtol')!r}")
    lengths = config.get("length_study", {}).get("length", [0.25, 0.35, 0.5, 0.65, 0.75, 1.0])
    try:  # a bad length grid is reported on its own
        lengths = [float(x) for x in (grid(lengths) if isinstance(lengths, (list, dict)) else [lengths])]
    except (TypeError, ValueError, KeyError):
        return problems
    if not any(math.isclose(x, get("table_2_1_length"), rel_tol=1e-9) for x in lengths):
        problems.append(
            f"convergence.table_2_1_length = {get('table_2_1_length')!r}: must be one of length_study.length "
            f"{lengths!r} (its 1x cube is the length study's)"
        )
    return problems


def _strict_validator_class(jsonschema):
    """Draft 2020-12 with integers that are ints (JSON Schema counts 5.0 as an integer; the engine does not)."""
    base = jsonschema.Draft202012Validator
    checker = base.TYPE_CHECKER.redefine("integer", lambda _, x: isinstance(x, int) and not isinstance(x, bool))
    return jsonschema.validators.extend(base, type_checker=checker)


def validate_config(config: dict, schema_path) -> dict:
    """A validated copy of ``config`` with defaults filled in; raises :class:`ConfigError` naming each bad key."""
    import jsonschema

    if not isinstance(config, dict):
        raise ConfigError(f"<config> = {config!r}: must be a mapping of keys to values")
    schema = load_yaml(schema_path)
    validator = _strict_validator_class(jsonschema)(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: (list(map(str, e.absolute_path)), e.validator))
    problems = [_explain(e) for e in errors]
    if not problems:
        problems = _semantic_problems(config, schema)
    if problems:
        unique = list(dict.fromkeys(problems))
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(unique))
    out = copy.deepcopy(config)
    _fill_defaults(out, schema, schema)
    return out


def load_config(path, schema_path) -> dict:
    """Read, validate and complete a YAML config."""
    return validate_config(load_yaml(Path(path)), schema_path)


def input_files(value) -> list[str]:
    """The user's files a config value names: outline wheels' ``file`` (any depth) and a medium file (``*.toml``).

    The workflow puts their contents' digests into the rules' params, so an edited file reruns what reads it.
    """
    found = []
    if isinstance(value, str) and value.endswith(".toml"):
        found.append(value)
    elif isinstance(value, dict):
        if value.get("design") == "outline" and isinstance(value.get("file"), str):
            found.append(value["file"])
        for item in value.values():
            found.extend(input_files(item))
    elif isinstance(value, list):
        for item in value:
            found.extend(input_files(item))
    return sorted(set(found))


def file_digests(value) -> dict[str, str]:
    """SHA-256 of each file :func:`input_files` finds in ``value`` ("missing" where it does not exist)."""
    import hashlib

    digests = {}
    for name in input_files(value):
        path = Path(name)
        digests[name] = hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else "missing"
    return digests
