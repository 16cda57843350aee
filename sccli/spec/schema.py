"""The JSON Schema (draft-07) of scenario files, generated from :mod:`sccli.spec.registry`.

``scp schema`` prints :func:`scenario_schema`; editors with yaml-language-server read it
through the ``# yaml-language-server: $schema=...`` line at the top of a scenario file.
The schema checks form (keys, types, signs); what needs the mechanism (vector sizes,
reachability) is checked by ``scp validate``.
"""

from __future__ import annotations

from sccli.spec.registry import BLOCKS, Spec

#: A number written as a string (YAML reads ``1e-6`` without a dot as a string).
NUMBER_TEXT = r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$"
#: An angle with a unit or as a fraction of pi (:func:`sccli.spec.fields.parse_angle`).
ANGLE_TEXT = (
    r"^\s*[-+]?\s*((\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*(deg|rad)?"
    r"|(\d+\.?\d*|\.\d+)?\s*\*?\s*pi\s*(/\s*\d+\.?\d*)?\s*(rad)?)\s*$"
)

NUMBER = {"anyOf": [{"type": "number"}, {"type": "string", "pattern": NUMBER_TEXT}]}
ANGLE = {"anyOf": [{"type": "number"}, {"type": "string", "pattern": ANGLE_TEXT}]}
POSITIVE = {"anyOf": [{"type": "number", "exclusiveMinimum": 0},
                      {"type": "string", "pattern": NUMBER_TEXT}]}  # fmt: skip
NUMBERS = {"type": "array", "items": NUMBER, "minItems": 1}
NONNEGATIVE = {
    "anyOf": [{"type": "number", "minimum": 0}, {"type": "string", "pattern": NUMBER_TEXT}]
}
SIGN = {"enum": [1, -1, "+", "-", "+1", "-1"]}
CYLINDRICAL = {
    "type": "object",
    "properties": {"r": NUMBER, "angle": ANGLE, "z": NUMBER},
    "required": ["r", "angle"],
    "additionalProperties": False,
}
NAMES = {"type": "array", "items": {"type": "string"}, "minItems": 1}

#: JSON Schema fragment of each value type of the registry.
TYPES = {
    "string": {"type": "string"},
    "number": NUMBER,
    "positive": POSITIVE,
    "nonnegative": NONNEGATIVE,
    "nonzero": {"allOf": [NUMBER, {"not": {"const": 0}}]},
    "angle": ANGLE,
    "boolean": {"type": "boolean"},
    "sign": SIGN,
    "direction": {"enum": [1, -1, "+1", "-1", "+", "-", "1", "both"]},
    "numbers": NUMBERS,
    "angles": {"type": "array", "items": ANGLE, "minItems": 1},
    "signs": {"type": "array", "items": SIGN, "minItems": 1},
    "pair": {"type": "array", "items": NUMBER, "minItems": 2, "maxItems": 2},
    "range": {
        "type": "array",
        "items": {"anyOf": [NUMBER, {"type": "null"}]},
        "minItems": 2,
        "maxItems": 2,
    },  # fmt: skip
    "poses": {"type": "array", "items": NUMBERS, "minItems": 3},
    "point": {"anyOf": [NUMBERS, CYLINDRICAL]},
    "lengths": {"anyOf": [POSITIVE, {"type": "array", "items": POSITIVE, "minItems": 1}]},
    "gain": {"anyOf": [POSITIVE, {"type": "array", "items": POSITIVE, "minItems": 1}]},
    "nonnegatives": {
        "anyOf": [NONNEGATIVE, {"type": "array", "items": NONNEGATIVE, "minItems": 1}]
    },
    "inertia": {
        "anyOf": [
            NUMBER,
            NUMBERS,
            {"type": "array", "items": NUMBERS, "minItems": 3, "maxItems": 3},
        ]
    },
    "load": {
        "anyOf": [
            NUMBER,
            NUMBERS,
            {"type": "array", "items": {"anyOf": [NUMBER, NUMBERS]}, "minItems": 1},
        ]
    },
    "orientation_to": {"anyOf": [ANGLE, {"type": "array", "items": ANGLE, "minItems": 1}]},
    "names": NAMES,
    "expressions": {
        "type": "array",
        "items": {"type": "string", "maxLength": 2000},
        "minItems": 1,
    },  # fmt: skip
    "params": {"type": "object", "additionalProperties": NUMBER},
    "b": {"anyOf": [{"allOf": [NUMBER, {"not": {"const": 0}}]}, {"$ref": "#/definitions/run.b"}]},
    "path": {"oneOf": [{"$ref": f"#/definitions/{b}"} for b in BLOCKS if b.startswith("path.")]},
}


def fragment(spec: Spec) -> dict:
    """The schema of one field: its type's fragment, description (with unit), default."""
    kind = spec.type
    if kind.startswith("block:"):
        body = {"$ref": f"#/definitions/{kind[6:]}"}
    elif kind.startswith("legs:"):
        body = {"type": "array", "items": {"$ref": f"#/definitions/leg.{kind[5:]}"},
                "minItems": 1}  # fmt: skip
    elif kind == "branch":
        choice = {"enum": list(spec.values)}
        body = {"anyOf": [choice, {"type": "array", "items": choice, "minItems": 1}]}
    elif kind == "choice":
        body = {"enum": list(spec.values)} if len(spec.values) > 1 else {"const": spec.values[0]}
    elif kind == "mechanism":
        body = {
            "anyOf": [{"type": "string", "description": "A name from mechanisms.yaml"}]
            + [{"$ref": f"#/definitions/{b}"} for b in BLOCKS if b.startswith("mechanism.")]
        }
    else:
        body = dict(TYPES[kind])
    unit = f" ({spec.unit})" if spec.unit else ""
    out = {"description": spec.doc + unit, **body}
    if spec.default is not None:
        out["default"] = spec.default
    return out


def block_schema(name: str) -> dict:
    """The schema of one block: a mapping of its fields, no others."""
    specs = BLOCKS[name]
    out = {
        "type": "object",
        "properties": {s.name: fragment(s) for s in specs},
        "additionalProperties": False,
    }
    required = [s.name for s in specs if s.required]
    if required:
        out["required"] = required
    return out


def scenario_schema(mechanisms: list[str] | None = None) -> dict:
    """The JSON Schema of a scenario file; ``mechanisms`` (library names) become an enum."""
    top = block_schema("scenario")
    if mechanisms:
        top["properties"]["mechanism"]["anyOf"][0]["enum"] = sorted(mechanisms)
    return {
        "$schema": "http://json-schema.org/draft-07/schema#",
        "title": "sccli scenario",
        "description": "A mechanism, a path for its output link, a start and run settings"
        " (scp classify / track / compare). Angles in radians or strings such as '135deg',"
        " '3pi/4'; lengths in metres.",
        **top,
        "definitions": {b: block_schema(b) for b in BLOCKS if b != "scenario"},
    }
