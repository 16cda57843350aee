"""Scenario files: a mechanism, a path, a start and run settings.

Scenario format (YAML; angles in radians, or strings like ``135deg``, ``3pi/4``)::

    name: five_bar_paper
    description: one line
    mechanism: five_bar_paper            # a library name, or an inline mapping
    path: {type: line, start: [0, -1.5], angle: 135deg, s_range: [-3, 3]}
    start: {theta: [-90deg, -90deg], s: 0}   # or {modes: [-1, 1]}: inverse kinematics
    run: {duration: 14, b: 1, gain: 10, rate: 1000, integrator: rk4}
    classify: {tol: 1.0e-6, near_tol: 0.1, direction: +1, max_arc: 100}
    payload: {mass: 1.0, wrench: {force: [0, -5]}}   # optional, see sccli.spec.dynamics
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sccli.core import sc
from sccli.core.paths import Line
from sccli.mechanisms import Mechanism, Unreachable
from sccli.spec import path_specs
from sccli.spec.classify import classify_settings
from sccli.spec.dynamics import build_dynamics, mechanism_block
from sccli.spec.fields import Field, SpecError
from sccli.spec.library import build_mechanism, library_entry
from sccli.spec.overrides import apply_overrides
from sccli.spec.registry import defaults, keys
from sccli.spec.run import RunSettings, run_settings
from sccli.spec.yamlio import read_builtin, read_yaml

SCENARIO_DIR = Path(__file__).resolve().parent.parent / "scenarios"
_TOP = keys("scenario")


@dataclass(frozen=True)
class Scenario:
    """A validated scenario.

    Attributes
    ----------
    q0 : ndarray, shape (n+1,)
        Start in augmented coordinates ``(s, theta)``; it may lie off ``eta = 0``.
    start_note : str
        How ``q0`` was obtained (explicit or by inverse kinematics with which modes).
    run, classify : Field
        The raw ``run`` and ``classify`` blocks (validated on load like the rest).
    track_settings : RunSettings
        The validated ``run`` block (:func:`sccli.spec.run.run_settings`).
    classify_options : dict
        The validated ``classify`` block (:func:`sccli.spec.classify.classify_settings`):
        ``tol``, ``near_tol``, ``direction`` (the block's, else :func:`tracking_direction`)
        and those given of ``max_arc`` and ``step``.
    """

    name: str
    description: str
    mechanism: Mechanism
    path: object
    q0: np.ndarray
    start_note: str
    run: Field
    classify: Field
    source: str
    track_settings: RunSettings
    classify_options: dict
    document: dict = field(repr=False, default_factory=dict)
    dynamics: object = None  #: the lumped inertial model (sccli.spec.dynamics), or None

    @property
    def tolerances(self) -> tuple[float, float]:
        """``(tol, near_tol)`` of the ``classify`` block."""
        return self.classify_options["tol"], self.classify_options["near_tol"]


def known_scenarios() -> list[str]:
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def scenario_file(name_or_path: str) -> Path:
    """A YAML file path as given, or the file of a built-in scenario of that name.

    Refused (SpecError naming the argument): a folder, a pattern (``*`` is not expanded),
    a name the file system cannot hold, a built-in name that does not exist."""
    shown = _argument(name_or_path)
    if not name_or_path.strip():
        raise SpecError("SCENARIO: expected a scenario file or a built-in name, got ''")
    path = Path(name_or_path)
    builtin = SCENARIO_DIR / f"{name_or_path}.yaml"
    try:
        as_file = path.suffix in (".yaml", ".yml") or path.exists()
        kind = "folder" if path.is_dir() else "file" if path.is_file() else None
        found = builtin.is_file() and builtin.parent == SCENARIO_DIR
    except (OSError, ValueError) as e:  # a name too long, a NUL byte, a lone surrogate
        reason = getattr(e, "strerror", None) or str(e)
        raise SpecError(f"SCENARIO {shown}: not a usable file name ({reason})") from None
    if as_file:
        if kind == "folder":
            raise SpecError(f"SCENARIO {shown}: is a folder, not a scenario file")
        if kind is None:
            pattern = any(c in name_or_path for c in "*?[")
            hint = " (a pattern is not expanded here: name one file)" if pattern else ""
            raise SpecError(f"{name_or_path}: no such scenario file{hint}")
        return path
    if not found:
        raise SpecError(
            f"SCENARIO {shown}: unknown scenario: not a file and not built in;"
            f" built-in scenarios: {', '.join(known_scenarios())}"
        )
    return builtin


def _argument(text: str) -> str:
    """A command-line argument quoted for a message (cut to 60 characters, escapes shown)."""
    shown = repr(text)
    return shown if len(shown) <= 60 else shown[:57] + "..."


def load_scenario(name_or_path: str, overrides: list[str] = ()) -> Scenario:
    """Read, override (``--set``), validate and build a scenario."""
    document, label, stem = read_scenario(name_or_path)
    document = apply_overrides(document, list(overrides), library_entry)
    return build_scenario(Field(document, "", label), default_name=stem)


def read_scenario(name_or_path: str) -> tuple[dict, str, str]:
    """The raw scenario document, the label errors name it by, and its default name."""
    path = scenario_file(name_or_path)
    builtin = path.parent == SCENARIO_DIR
    document = read_builtin(path) if builtin else read_yaml(path)
    label = f"{path.stem} (built-in)" if builtin else str(path)
    if not isinstance(document, dict):
        raise SpecError(f"{label}: expected a mapping of scenario fields at the top level")
    return document, label, path.stem


def build_scenario(f: Field, default_name: str = "scenario", built: dict | None = None) -> Scenario:
    """The validated :class:`Scenario` of the document ``f``.

    ``built``: mechanisms and dynamics models already built from equal document blocks
    (:func:`sccli.spec.variants.load_variants` keeps one for its variants: those that change
    only the path or the start share one mechanism; both are immutable), and so are the run
    settings of equal ``run`` blocks.
    """
    f.mapping(_TOP)
    mechanism = _once(built, ("mechanism", f.value.get("mechanism")),
                      lambda: build_mechanism(f["mechanism"]))  # fmt: skip
    path = build_path(f["path"], mechanism)
    q0, note = build_start(f.get("start", {}), mechanism, path)
    run, options = f.get("run", {}).mapping(), f.get("classify", {}).mapping()
    settings = _once(built, ("run", f.value.get("run"), mechanism.n),
                     lambda: run_settings(run, mechanism.n))  # fmt: skip
    classify_options = classify_settings(options)
    classify_options.setdefault("direction", tracking_direction(mechanism, path, q0, settings))
    payload = f["payload"] if f.has("payload") else None
    blocks = ("dynamics", f.value.get("mechanism"), f.value.get("payload"))
    dynamics = _once(built, blocks, lambda: build_dynamics(mechanism_block(f["mechanism"]),
                                                           payload, mechanism))  # fmt: skip
    return Scenario(
        name=f.get("name", default_name).string(),
        description=f.get("description", "").string(),
        mechanism=mechanism,
        path=path,
        q0=q0,
        start_note=note,
        run=run,
        classify=options,
        source=f.file,
        track_settings=settings,
        classify_options=classify_options,
        document=f.value,
        dynamics=dynamics,
    )


def _once(built: dict | None, block: tuple, make):
    """``make()``, or what it made for an equal document ``block`` before (``built``)."""
    if built is None:
        return make()
    key = repr(block)
    if key not in built:
        built[key] = make()
    return built[key]


def tracking_direction(mechanism: Mechanism, path, q0: np.ndarray, run: RunSettings) -> int:
    """The way ``scp track`` first moves along ``s`` (the sign of ``b nu_0`` at the start):
    classify's default direction, so that both commands list the events in the same order."""
    b = run.b(0.5 * run.duration)  # past any start ramp
    return sc.s_direction(sc.linearize(mechanism, path, q0), b)


def build_path(f: Field, mechanism: Mechanism):
    f.mapping()
    kind = f.get("type", defaults("path.line")["type"]).choice(sorted(PATH_BUILDERS))
    return PATH_BUILDERS[kind](f, mechanism)


def build_line(f: Field, mechanism: Mechanism) -> Line:
    f.mapping(keys("path.line", without=("orientation",)))  # point platforms: no orientation
    dim = mechanism.platform.pose_size
    start = f["start"].vector(dim, kind="coordinate")
    if f.has("angle") == f.has("direction"):
        raise f.error("give exactly one of 'angle' (planar) or 'direction'")
    if f.has("angle"):
        if dim != 2:
            raise f["angle"].error(
                f"an angle defines a planar line; give 'direction' ({dim} values)"
            )
        a = f["angle"].angle()
        direction = np.array([np.cos(a), np.sin(a)])
    else:
        direction = path_specs.unit(f["direction"], f["direction"].vector(dim), "direction")
    return Line(start, direction, s_range(f))


def s_range(f: Field) -> tuple[float, float]:
    """Optional ``s_range: [lo, hi]`` (``null`` for an open end); refuses an empty range."""
    if not f.has("s_range"):
        return (-np.inf, np.inf)
    r = f["s_range"]
    if not isinstance(r.value, list) or len(r.value) != 2:
        raise r.error("expected [lo, hi]")
    lo = -np.inf if r.value[0] is None else r[0].coordinate()
    hi = np.inf if r.value[1] is None else r[1].coordinate()
    if not lo < hi:
        raise r.error(f"empty range: lo ({lo:g}) must be below hi ({hi:g})")
    return (lo, hi)


def build_start(f: Field, mechanism: Mechanism, path) -> tuple[np.ndarray, str]:
    f.mapping(keys("start"))
    n = mechanism.n
    s0 = f.get("s", defaults("start")["s"]).coordinate()
    lo, hi = path.s_range
    if not lo <= s0 <= hi:
        raise f["s"].error(f"start s = {s0:g} lies outside path.s_range [{lo:g}, {hi:g}]")
    if f.has("theta") and f.has("modes"):
        raise f.error("give either 'theta' or 'modes', not both")
    refine = getattr(mechanism, "refine_start", None)  # mechanisms without closed-form IK
    if f.has("theta"):
        theta = f["theta"].vector(n, kind="angle")
        if refine is None:
            _check_reachable(f, mechanism, path, s0)
            return np.concatenate([[s0], theta]), "explicit theta"
        result = refine(path.gamma(s0), theta)
        if not result.success:
            raise f["theta"].error(result.message)
        note = f"theta refined onto eta = 0 by Newton's method ({result.iterations} iterations)"
        return np.concatenate([[s0], result.theta]), note
    if refine is not None:
        raise (f["modes"] if f.has("modes") else f).error(
            f"mechanism type {mechanism.kind!r} has no closed-form inverse kinematics, so"
            " working modes cannot place the start; give start.theta (it is refined onto"
            " eta = 0 by Newton's method)"
        )
    if f.has("modes"):
        modes = np.array([m.sign() for m in f["modes"].items()])
        if len(modes) != n:
            raise f["modes"].error(f"expected {n} values, got {len(modes)}")
        where = f["modes"]
    else:
        modes, where = np.ones(n, dtype=int), f
    try:
        theta = mechanism.inverse(path.gamma(s0), modes)
    except Unreachable as e:
        raise where.error(f"the path's start pose is not reachable: {e}") from None
    note = "inverse kinematics, modes " + " ".join(f"{m:+d}" for m in modes)
    return np.concatenate([[s0], theta]), note


def _check_reachable(f: Field, mechanism: Mechanism, path, s0: float) -> None:
    """An explicit start whose path pose no configuration reaches is bad input."""
    gap = mechanism.reach_gap(path.gamma(s0))
    if np.any(gap > 0):
        chain = int(np.argmax(gap))
        raise f.get("s").error(
            f"the path's pose at s = {s0:g} ({path.describe()}) is not reachable: chain"
            f" {chain + 1} misses it by {gap[chain]:.6g}"
        )


PATH_BUILDERS = {
    "line": path_specs.build_line,
    "arc": path_specs.build_arc,
    "spline": path_specs.build_spline,
}
