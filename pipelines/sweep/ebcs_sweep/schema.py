"""The structure of a sweep config: what schema/sweep.schema.yaml says (keys, types, ranges,
choices), checked with jsonschema, the schema Snakemake's `validate` applies too. One owner for
the structure: plan.py checks only what a schema cannot say (files exist, names are unique, a
direction set's keys fit its mode, options that ebcs-synthesize knows).

jsonschema's own messages name the schema ("Additional properties are not allowed ('sample'
was unexpected)"); the messages here name the key, as a person writes the config:
"sweep.yaml: unknown key 'sample' (did you mean 'samples'?)".
"""
from __future__ import annotations

import difflib
import os
import re


class ConfigError(Exception):
    """A sweep config that cannot run; the message names the file and the key."""


# The lists whose entries make the grid: empty, there is nothing to run.
GRID_LISTS = {"parts", "grippers", "direction_sets", "grids", "samples", "seeds", "threads"}
TYPE_WORDS = {"integer": "a whole number", "number": "a number", "string": "a text",
              "boolean": "true or false", "object": "a mapping", "array": "a list"}
# Which error of several at one key is told first: the key's own name before its value.
ORDER = {"additionalProperties": 0, "required": 1, "oneOf": 2}


def schema_path() -> str:
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                        "schema", "sweep.schema.yaml")


def near(word, choices) -> str:
    m = difflib.get_close_matches(str(word), sorted(map(str, choices)), n=1, cutoff=0.5)
    return f" (did you mean '{m[0]}'?)" if m else ""


def key_path(path) -> str:
    text = ""
    for p in path:
        text += f"[{p}]" if isinstance(p, int) else (f".{p}" if text else str(p))
    return text


def _range_words(schema) -> str:
    lo = ("[", schema["minimum"]) if "minimum" in schema else \
        ("(", schema["exclusiveMinimum"]) if "exclusiveMinimum" in schema else None
    hi = ("]", schema["maximum"]) if "maximum" in schema else \
        (")", schema["exclusiveMaximum"]) if "exclusiveMaximum" in schema else None
    kind = TYPE_WORDS.get(schema.get("type"), "a number")
    if lo and hi:
        return f"{kind} in {lo[0]}{lo[1]}, {hi[1]}{hi[0]}"
    if lo:
        return f"{kind} {'>=' if lo[0] == '[' else '>'} {lo[1]}"
    if hi:
        return f"{kind} {'<=' if hi[0] == ']' else '<'} {hi[1]}"
    return kind


PY_TYPES = {"string": str, "boolean": bool, "object": dict, "array": list}


def _is_type(value, t) -> bool:
    if t == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    if t == "number":
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    return isinstance(value, PY_TYPES[t])


def _branch_errors(error):
    """Of a oneOf that failed: the errors of the branch the value was meant for (the one whose
    type it has), or None when it has none of the branches' types."""
    by_branch = {}
    for sub in error.context:
        by_branch.setdefault(sub.schema_path[0], []).append(sub)
    for i, branch in enumerate(error.schema["oneOf"]):
        types = branch.get("type")
        types = [types] if isinstance(types, str) else (types or [])
        if any(_is_type(error.instance, t) for t in types):
            return by_branch.get(i, [])
    return None


def explain(error, config) -> str:
    """What one jsonschema error says, in the words of the config's keys."""
    where = key_path(error.absolute_path)
    at = f"{where}: " if where else ""
    v, s = error.instance, error.schema
    kind = error.validator
    if kind == "additionalProperties":
        extra = sorted(set(v) - set(s.get("properties", {})), key=str)
        return f"{at}unknown key '{extra[0]}'{near(extra[0], s.get('properties', {}))}"
    if kind == "required":
        missing = re.search(r"'([^']*)' is a required property", error.message)
        return f"{at}missing key '{missing.group(1) if missing else error.message}'"
    if kind == "oneOf":
        if not where and isinstance(v, dict):  # the grid: its three keys, or `grids`
            if "grids" in v:
                k = next(k for k in ("parts", "grippers", "direction_sets") if k in v)
                return f"'{k}' cannot be given together with 'grids' (give each grid its own '{k}')"
            k = next(k for k in ("parts", "grippers", "direction_sets") if k not in v)
            return f"missing key '{k}' (or give 'grids')"
        errors = _branch_errors(error)
        if errors:
            return explain(first(errors), config)
        kinds = []
        for b in s["oneOf"]:
            t = b.get("type")
            kinds.append(_range_words(b) if t in ("integer", "number") else
                         "a list of them" if t == "array" else TYPE_WORDS.get(t, str(t)))
        return f"{where} must be {' or '.join(dict.fromkeys(kinds))}, not {v!r}"
    if kind == "type":
        t = s["type"]
        words = " or ".join(TYPE_WORDS.get(x, x) for x in ([t] if isinstance(t, str) else t))
        if t in ("integer", "number"):
            words = _range_words(s)
        return f"{where} must be {words}, not {v!r}"
    if kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        return f"{where} must be {_range_words(s)}, not {v!r}"
    if kind == "minItems":
        last = [p for p in error.absolute_path if not isinstance(p, int)]
        if last and last[-1] in GRID_LISTS:
            return f"{where}: the grid is empty"
        return f"{where} must be a non-empty list"
    if kind == "minLength":
        return f"{where} must be a non-empty text"
    if kind == "enum":
        return f"{where} must be one of {', '.join(map(str, s['enum']))}, not {v!r}{near(v, s['enum'])}"
    if kind == "pattern":
        return (f"{where}: '{v}' is not a name (letters, digits, '.', '_' and '-', "
                "starting with a letter or digit)")
    if kind == "uniqueItems":
        return f"{where} lists a value twice"
    return f"{at}{error.message}"


def first(errors):
    return sorted(errors, key=lambda e: ([str(p) for p in e.absolute_path],
                                         ORDER.get(e.validator, 9)))[0]


def check_schema(config, config_file: str):
    """Raises ConfigError naming the file and the key for the first error of the schema."""
    import jsonschema
    import yaml
    with open(schema_path()) as f:
        schema = yaml.safe_load(f)
    if not isinstance(config, dict):
        raise ConfigError(f"{config_file}: a sweep config is a mapping of keys (name, parts, ...)")
    errors = list(jsonschema.Draft7Validator(schema).iter_errors(config))
    if errors:
        raise ConfigError(f"{config_file}: {explain(first(errors), config)}")
