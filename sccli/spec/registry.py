"""Every field of a scenario file, described once: name, type, unit, default, meaning.

The validators (:mod:`sccli.spec.scenario`, ``run``, ``classify``, ``path_specs``,
``builders``, ``equations``) take their allowed keys and defaults from :data:`BLOCKS`, and
:mod:`sccli.spec.schema` generates the JSON Schema of ``scp schema`` from the same table, so
the two cannot drift apart.

A block is a mapping of the file (``run``, ``path.line``, ``leg.spatial_rotary_rod``, ...);
each :class:`Spec` names its value's type, a key of :data:`sccli.spec.schema.TYPES` (or
``"block:NAME"`` for a nested block).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from sccli.core import sc


@dataclass(frozen=True)
class Spec:
    """One field of a block.

    Attributes
    ----------
    name : str
    type : str
        A key of :data:`sccli.spec.schema.TYPES`, or ``block:NAME`` (a nested block).
    doc : str
        What the field means (the schema's description).
    unit : str
        ``m``, ``s``, ``Hz``, ``rad`` ... (empty: none).
    default : Any
        The value used when the field is absent (``None``: none, or computed; see ``doc``).
    required : bool
    values : tuple
        The allowed values of a ``choice``.
    """

    name: str
    type: str
    doc: str
    unit: str = ""
    default: Any = None
    required: bool = False
    values: tuple = ()


_PLACE = "metres; a list, or {r, angle, z} about the z axis"
_DYNAMICS = Spec("dynamics", "block:dynamics", "Lumped inertial data for scp track --dynamics")
_PER_CHAIN = "one number for every chain, or a list of one per chain"
_RANGE = Spec("s_range", "range", "[lo, hi] range of the path parameter s (null: an open end)")

BLOCKS: dict[str, tuple[Spec, ...]] = {
    "scenario": (
        Spec("name", "string", "Scenario name (default: the file name without .yaml)"),
        Spec("description", "string", "One line shown by scp scenarios"),
        Spec("mechanism", "mechanism", "A name from mechanisms.yaml, or an inline mechanism",
             required=True),
        Spec("path", "path", "The output link's path, parametrised by s", required=True),
        Spec("start", "block:start", "Where the run starts (default: s = 0, modes all +1)"),
        Spec("run", "block:run", "Settings of scp track and scp compare"),
        Spec("classify", "block:classify", "Settings of scp classify"),
        Spec("payload", "block:payload", "Payload and external wrench on the platform"
             " (scp track --dynamics)"),
    ),
    "start": (
        Spec("theta", "angles", "Actuator coordinates, one per chain (rad for rotary"
             " actuators, m for prismatic); may lie off eta = 0"),
        Spec("modes", "signs", "Working mode (elbow sign, +1 or -1) per chain, for inverse"
             " kinematics; instead of theta"),
        Spec("s", "number", "Path parameter at the start", default=0.0),
    ),
    "run": (
        Spec("duration", "positive", "Simulated time", "s", 10.0),
        Spec("b", "b", "Scale factor b of nu (eq. 19): a number, or a profile", default=1.0),
        Spec("gain", "gain", "Lambda (eq. 17, 19): a positive number or one per chain",
             default=10.0),
        Spec("rate", "positive", "Control rate: RK4 step and output sampling", "Hz", 1000.0),
        Spec("integrator", "choice", "rk4 (fixed step) or adaptive (solve_ivp)", default="rk4",
             values=("adaptive", "rk4")),
        Spec("normalize", "boolean", "Use nu/|nu|, so that b is the speed along the curve",
             default=False),
        Spec("transient", "nonnegative", "|eta| after this time is the tracking error"
             " (default 3 s, or half a shorter run)", "s"),
        Spec("rtol", "positive", "Relative tolerance of the adaptive integrator",
             default=1e-10),
        Spec("atol", "positive", "Absolute tolerance of the adaptive integrator",
             default=1e-12),
        Spec("branch", "branch", "At a Type B point: stall, continue or switch, or a list with"
             " one choice per encounter, e.g. [switch, continue]", default="stall",
             values=("stall", "continue", "switch")),
        Spec("dynamics", "boolean", "Also compute the motor torques (needs the mechanism's"
             " dynamics block or a payload)", default=False),
    ),
    "run.b": (
        Spec("profile", "choice", "constant, or quintic start and stop ramps",
             default="constant", values=("constant", "quintic")),
        Spec("value", "nonzero", "b between the ramps", required=True),
        Spec("ramp", "pair", "[up, down] ramp durations (quintic only)", "s"),
        Spec("sign", "sign", "+1 or -1: multiplies value", default=1),
    ),
    "classify": (
        Spec("tol", "positive", "Singular below this scale-free measure", default=sc.TOL),
        Spec("near_tol", "positive", "Near-singular between tol and this",
             default=sc.NEAR_TOL),
        Spec("direction", "direction", "+1 (towards increasing s), -1 or both; default: the"
             " way scp track first moves (sign of b nu_0)"),
        Spec("max_arc", "positive", "Largest arc length traced per direction", default=100.0),
        Spec("step", "positive", "Largest continuation step (default: automatic)"),
    ),
    "path.line": (
        Spec("type", "choice", "Path type", default="line", values=("line",)),
        Spec("start", "numbers", "Pose at s = 0: position (m), then orientation (rad)",
             required=True),
        Spec("angle", "angle", "Direction of a planar line (instead of direction)", "rad"),
        Spec("direction", "numbers", "Position direction (normalised)"),
        Spec("orientation", "block:orientation", "How the orientation changes with s"
             " (default: constant; not on point platforms)"),
        _RANGE,
    ),
    "path.arc": (
        Spec("type", "choice", "Path type", required=True, values=("arc",)),
        Spec("center", "numbers", "Centre of the circle", "m", required=True),
        Spec("start", "numbers", "Pose at s = 0 (on the circle)", required=True),
        Spec("axis", "numbers", "Axis the arc turns about (3-D only)", default=[0.0, 0.0, 1.0]),
        Spec("orientation", "block:orientation", "How the orientation changes with s"),
        _RANGE,
    ),
    "path.spline": (
        Spec("type", "choice", "Path type", required=True, values=("spline",)),
        Spec("waypoints", "poses", "At least 3 distinct poses; s is the chord length",
             required=True),
        _RANGE,
    ),
    "orientation": (
        Spec("to", "orientation_to", "Orientation reached at s = at (rad; a rotation vector"
             " in 3-D, phi in the plane); the turn continues past it at the same rate"),
        Spec("at", "positive", "Path parameter at which 'to' is reached", default=1.0),
        Spec("interpolate", "choice", "axis: one fixed axis; rotvec: linear rotation vector",
             default="axis", values=("axis", "rotvec")),
        Spec("axis", "numbers", "Turning axis (3-D, with rate)"),
        Spec("rate", "number", "Turn rate about axis (instead of to)", "rad per unit s"),
    ),
    "mechanism.planar_rotary_rod": (
        Spec("type", "choice", "Leg model", required=True, values=("planar_rotary_rod",)),
        Spec("description", "string", "One line"),
        Spec("source", "string", "Where the geometry comes from"),
        Spec("platform", "choice", "Platform", required=True, values=("point2", "planar_pose")),
        Spec("legs", "legs:planar_rotary_rod", "One leg per degree of freedom", required=True),
        Spec("params", "params", "Named numbers (unused by leg models)"),
        _DYNAMICS,
    ),
    "mechanism.spatial_rotary_rod": (
        Spec("type", "choice", "Leg model", required=True, values=("spatial_rotary_rod",)),
        Spec("description", "string", "One line"),
        Spec("source", "string", "Where the geometry comes from"),
        Spec("platform", "choice", "Platform", required=True,
             values=("point3", "spatial_pose")),
        Spec("legs", "legs:spatial_rotary_rod", "One leg per degree of freedom", required=True),
        Spec("params", "params", "Named numbers (unused by leg models)"),
        _DYNAMICS,
    ),
    "mechanism.prismatic": (
        Spec("type", "choice", "Leg model", required=True, values=("prismatic",)),
        Spec("description", "string", "One line"),
        Spec("source", "string", "Where the geometry comes from"),
        Spec("platform", "choice", "Platform", required=True,
             values=("point2", "point3", "planar_pose", "spatial_pose")),
        Spec("legs", "legs:prismatic", "One leg per degree of freedom", required=True),
        Spec("params", "params", "Named numbers (unused by leg models)"),
        _DYNAMICS,
    ),
    "mechanism.equations": (
        Spec("type", "choice", "Constraints written out", required=True, values=("equations",)),
        Spec("description", "string", "One line"),
        Spec("source", "string", "Where the equations come from"),
        Spec("outputs", "names", "Output coordinates (the pose, in the path's order)",
             required=True),
        Spec("actuators", "names", "Actuator coordinates, one per output", required=True),
        Spec("params", "params", "Named numbers used in the constraints"),
        Spec("constraints", "expressions", "phi_i(p, theta) = 0, one per chain", required=True),
        Spec("scale", "lengths", "Length per unit actuator coordinate (measures)", "m",
             default=1.0),
    ),
    "leg.planar_rotary_rod": (
        Spec("base", "point", f"Actuated joint ({_PLACE})", required=True),
        Spec("arm", "positive", "Arm length", "m", required=True),
        Spec("rod", "positive", "Rod length", "m", required=True),
        Spec("attach", "point", "Rod end on the platform, platform coordinates", "m",
             default=[0.0, 0.0]),
    ),
    "leg.spatial_rotary_rod": (
        Spec("base", "point", f"Actuated joint ({_PLACE})", required=True),
        Spec("axis", "point", "Actuator axis (normalised; theta positive about it)",
             required=True),
        Spec("zero", "point", "Arm direction at theta = 0 (its part perpendicular to axis;"
             " default: the base point's direction from the origin)"),
        Spec("arm", "positive", "Arm length", "m", required=True),
        Spec("rod", "positive", "Rod length", "m", required=True),
        Spec("attach", "point", "Rod end on the platform, platform coordinates", "m",
             default=[0.0, 0.0, 0.0]),
    ),
    "dynamics": (
        Spec("gravity", "numbers", "Gravity acceleration, one value per leg dimension"
             " (default: none)", "m/s^2"),
        Spec("platform", "block:body", "The platform body"),
        Spec("actuators", "block:dynamics.actuators", "Arms and motors (prismatic: legs)"),
        Spec("rods", "block:dynamics.rods", "Rods (prismatic: legs), split half and half"
             " between their ends"),
        Spec("source", "string", "Where the numbers come from"),
    ),
    "dynamics.actuators": (
        Spec("inertia", "nonnegatives", f"Arm inertia about the motor axis, kg m^2 (prismatic:"
             f" moving mass, kg); {_PER_CHAIN}", default=0.0),
        Spec("mass", "nonnegatives", f"Arm mass (rotary arms only); {_PER_CHAIN}", "kg",
             default=0.0),
        Spec("centre", "nonnegatives", f"Arm centre's distance from the motor axis (rotary"
             f" arms only); {_PER_CHAIN}", "m", default=0.0),
        Spec("rotor", "nonnegatives", f"Rotor inertia; {_PER_CHAIN}", "kg m^2", default=0.0),
        Spec("gear", "gain", f"Gear ratio, motor turns per arm turn (prismatic: rad/m);"
             f" {_PER_CHAIN}", default=1.0),
    ),
    "dynamics.rods": (
        Spec("mass", "nonnegatives", f"Rod mass; {_PER_CHAIN}", "kg", default=0.0),
    ),
    "body": (
        Spec("mass", "nonnegative", "Mass", "kg", default=0.0),
        Spec("centre", "numbers", "Centre of mass, platform coordinates", "m"),
        Spec("inertia", "inertia", "Inertia about the centre: a number (planar, or isotropic),"
             " three (diagonal) or a 3 x 3 list; none on a point platform", "kg m^2"),
    ),
    "payload": (
        Spec("mass", "nonnegative", "Payload mass", "kg", default=0.0),
        Spec("centre", "numbers", "Payload centre of mass, platform coordinates", "m"),
        Spec("inertia", "inertia", "Payload inertia about its centre (as platform.inertia)",
             "kg m^2"),
        Spec("wrench", "block:wrench", "External wrench at the platform origin, world frame"),
    ),
    "wrench": (
        Spec("s", "numbers", "Increasing s values of a table (absent: a constant wrench)"),
        Spec("force", "load", "Force (N): one vector, or one per entry of s"),
        Spec("moment", "load", "Moment about the origin (N m): planar a number, spatial three;"
             " one per entry of s in a table; not on point platforms"),
    ),
    "leg.prismatic": (
        Spec("base", "point", f"Base joint ({_PLACE})", required=True),
        Spec("attach", "point", "Leg end on the platform, platform coordinates", "m"),
    ),
}  # fmt: skip


def keys(block: str, *, without: tuple[str, ...] = ()) -> tuple[str, ...]:
    """The field names of ``block`` (what :meth:`Field.mapping` allows), in table order."""
    return tuple(s.name for s in BLOCKS[block] if s.name not in without)


def defaults(block: str) -> dict:
    """``{name: default}`` of the fields of ``block`` that have one."""
    return {s.name: s.default for s in BLOCKS[block] if s.default is not None}
