"""JSON Schema validation of mission data, with diagnostics at the offending YAML node.

Input: data and SourceMap from `yaml_source.load_yaml`. Output: a list of MC102 (shape) and
MC103 (quantity/unit) diagnostics; empty when the data matches `schemas/mission.schema.json`.
"""

from __future__ import annotations

import functools
import json
import re
from collections.abc import Iterator
from typing import Any

import jsonschema
import jsonschema.validators

from missionc.diagnostics import Diagnostic, did_you_mean
from missionc.resources import SCHEMA_DIR
from missionc.syntax import limits
from missionc.syntax.units import UNITS, Dim, to_si
from missionc.syntax.yaml_source import Path, SourceMap

_QUANTITY_REFS = {
    "#/$defs/length": Dim.LENGTH,
    "#/$defs/time": Dim.TIME,
    "#/$defs/speed": Dim.SPEED,
    "#/$defs/accel": Dim.ACCEL,
}


@functools.cache
def load_schema(name: str = "mission.schema.json") -> dict[str, Any]:
    with open(SCHEMA_DIR / name, encoding="utf-8") as f:
        schema: dict[str, Any] = json.load(f)
    return schema


@functools.cache
def _anchored(pattern: str) -> re.Pattern[str]:
    """A schema pattern with ECMA-262's `$` (the end of the text; Python's `$` also matches
    before a final newline, which let `"d2\\n"` pass as a name)."""
    if pattern.endswith("$") and not pattern.endswith("\\$"):
        pattern = pattern[:-1] + r"\Z"
    return re.compile(pattern)


def _pattern(
    validator: Any, pattern: str, instance: Any, schema: dict[str, Any]
) -> Iterator[jsonschema.ValidationError]:
    if validator.is_type(instance, "string") and not _anchored(pattern).search(instance):
        yield jsonschema.ValidationError(f"{instance!r} does not match {pattern!r}")


_Validator = jsonschema.validators.extend(  # type: ignore[no-untyped-call]
    jsonschema.Draft202012Validator, {"pattern": _pattern}
)


def _resolve(schema: dict[str, Any], root: dict[str, Any]) -> dict[str, Any]:
    while "$ref" in schema and schema["$ref"].startswith("#/$defs/"):
        name = schema["$ref"].split("/")[-1]
        merged = dict(root["$defs"][name])
        merged.setdefault("description", schema.get("description"))
        if schema["$ref"] in _QUANTITY_REFS:
            merged["x-quantity"] = schema["$ref"]
        schema = merged
    return schema


def _describe(schema: dict[str, Any]) -> str | None:
    d = schema.get("description")
    return f"this field is: {d}" if d else None


def validate(data: Any, smap: SourceMap) -> list[Diagnostic]:
    root = load_schema()
    validator = _Validator(root)
    out: list[Diagnostic] = []
    seen: set[tuple[Path, str]] = set()
    for err in sorted(
        validator.iter_errors(data), key=lambda e: (list(map(str, e.absolute_path)), e.validator)
    ):
        path: Path = tuple(err.absolute_path)
        schema = err.schema if isinstance(err.schema, dict) else {}
        if err.validator == "additionalProperties" and isinstance(err.instance, dict):
            allowed = sorted(schema.get("properties", {}))
            for key in sorted(set(err.instance) - set(allowed)):
                if ((*path, key), "extra") in seen:
                    continue
                seen.add(((*path, key), "extra"))
                where = ".".join(map(str, path)) or "the top level"
                hint = (  # past the diagnostics shown, no time spent on hints
                    did_you_mean(key, allowed)
                    if len(out) < limits.MAX_DIAGNOSTICS
                    else "remove the fields the schema does not know"
                )
                out.append(
                    Diagnostic(
                        "MC102",
                        f"unknown field `{_cut(key, 40)}` in {where}",
                        smap.span((*path, key), key=True),
                        hint,
                    )
                )
            continue
        if err.validator == "required":
            missing = str(err.message).split("'")[1] if "'" in str(err.message) else "?"
            prop = schema.get("properties", {}).get(missing, {})
            prop = _resolve(prop, root) if prop else {}
            where = ".".join(map(str, path)) or "the mission"
            out.append(
                Diagnostic(
                    "MC102",
                    f"missing field `{missing}` in {where}",
                    smap.span(path, key=True) if path else smap.span(()),
                    _describe(prop) or f"add `{missing}:`",
                )
            )
            continue
        if (path, "value") in seen:
            continue
        seen.add((path, "value"))
        quantity = None
        parent_ref = schema.get("$ref")
        if parent_ref in _QUANTITY_REFS:
            quantity = _QUANTITY_REFS[parent_ref]
        elif err.validator == "oneOf" and any(
            s.get("type") == "string" and "pattern" in s for s in schema.get("oneOf", [])
        ):
            quantity = _guess_dim(schema)
        if quantity is not None:
            try:
                to_si(err.instance, quantity)
                reason = f"expected a {quantity.value}"
            except ValueError as exc:
                reason = str(exc)
            out.append(
                Diagnostic(
                    "MC103",
                    f"invalid {quantity.value} {_short(err.instance)}: {reason}",
                    smap.span(path),
                    _units_hint(quantity),
                )
            )
            continue
        msg = _message(err)
        out.append(Diagnostic("MC102", msg, smap.span(path), _describe(schema)))
    return out


def _guess_dim(schema: dict[str, Any]) -> Dim | None:
    for s in schema.get("oneOf", []):
        pat = s.get("pattern", "")
        for dim, units in UNITS.items():
            if dim is not Dim.NUMBER and all(
                u.replace("^", "\\^") in pat or u in pat for u in units
            ):
                return dim
    return None


def _units_hint(dim: Dim) -> str:
    units = ", ".join(u for u in UNITS[dim] if u)
    return f'write a number in SI units or a string like "5 {next(iter(UNITS[dim]))}" ({units})'


def _short(value: object, width: int = 40) -> str:
    """`value` as Python writes it, cut to `width` characters for a message."""
    text = repr(value)
    return text if len(text) <= width else text[: width - 1] + "…"


def _cut(text: str, width: int = 200) -> str:
    return text if len(text) <= width else text[: width - 1] + "…"


def _message(err: jsonschema.ValidationError) -> str:
    where = ".".join(map(str, err.absolute_path)) or "the mission"
    v = err.validator
    if v == "type":
        return (
            f"`{where}` should be of type {err.validator_value}, got {type(err.instance).__name__}"
        )
    if v == "enum":
        options = ", ".join(f"`{o}`" for o in list(err.validator_value))  # type: ignore[arg-type]
        return f"`{where}` must be one of {options}, got {_short(err.instance)}"
    if v == "pattern":
        return f"`{where}` is not a valid name: {_short(err.instance)}"
    if v == "maxLength":
        return f"`{where}` is longer than {err.validator_value} characters: {_short(err.instance)}"
    if v in ("minItems", "maxItems"):
        return f"`{where}` has the wrong number of items ({len(list(err.instance))})"  # type: ignore[arg-type]
    if v in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        return f"`{where}` is out of range: {_cut(err.message)}"
    return f"`{where}`: {_cut(err.message)}"
