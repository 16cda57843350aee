"""Inertial data: a mechanism's ``dynamics`` block and a scenario's ``payload`` block.

Mechanism entry (library or inline; every key optional, SI units)::

    dynamics:
      gravity: [0, -9.81]              # m/s^2, one value per leg dimension (default: none)
      platform: {mass: 0.5, centre: [0, 0], inertia: 0.0}
      actuators: {inertia: 0.333, mass: 1.0, centre: 0.5, rotor: 0.0, gear: 1.0}
      rods: {mass: 0.5}
      source: where the numbers come from

``actuators`` fields are one number for every chain or a list of one per chain:
``inertia`` is the arm's inertia about the motor axis (kg m^2; for a prismatic leg its
moving mass, kg), ``mass`` and ``centre`` the arm's mass and its centre's distance from
the axis (rotary arms only), ``rotor`` and ``gear`` the motor's rotor inertia and the gear
ratio (motor turns per arm turn; rad/m for a prismatic leg). ``rods.mass`` is split half
and half between the rod's ends. ``platform.inertia`` is about the platform's centre: a
number on a planar pose; a number (isotropic), three (diagonal) or a 3 x 3 list in space;
a point platform has none.

Scenario::

    payload:
      mass: 1.0
      centre: [0, 0]
      inertia: 0.0
      wrench: {force: [0, -5]}                      # constant, at the platform origin
      # wrench: {s: [0, 1], force: [[0, 0], [0, -5]], moment: [0, 0.1]}   # linear in s
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from sccli.spec.fields import Field
from sccli.spec.library import library_entry, library_path
from sccli.spec.registry import defaults, keys

if TYPE_CHECKING:  # imported where a block is built: most runs have none
    from sccli.dynamics import model as lm

_DYNAMICS = keys("dynamics")
_BODY = keys("body")
_ACTUATORS = keys("dynamics.actuators")
_PAYLOAD = keys("payload")
_WRENCH = keys("wrench")
#: Leg models with a lumped inertial model.
MODELLED = ("planar_rotary_rod", "spatial_rotary_rod", "prismatic")


def mechanism_block(f: Field) -> Field | None:
    """The ``dynamics`` block of a scenario's ``mechanism`` (library name or inline), or None."""
    if isinstance(f.value, str):
        f = Field(library_entry(f.value, f), f.value, library_path().name)
    return f["dynamics"] if f.has("dynamics") else None


def build_dynamics(block: Field | None, payload: Field | None, mechanism):
    """The :class:`~sccli.dynamics.model.LumpedModel`, or None when neither block is given."""
    if block is None and payload is None:
        return None
    from sccli.dynamics import model as lm

    if not mechanism.diagonal or mechanism.kind not in MODELLED:
        where = block if block is not None else payload
        raise where.error(f"torques are not modelled for mechanism type {mechanism.kind!r}")
    block = block if block is not None else Field({}, "dynamics", "<none>")
    block.mapping(_DYNAMICS)
    dim = mechanism.legs.base.shape[1]
    n = mechanism.n
    gravity = block["gravity"].vector(dim) if block.has("gravity") else np.zeros(dim)
    acts = block.get("actuators", {}).mapping(_ACTUATORS)
    if mechanism.kind == "prismatic":
        for key in ("mass", "centre"):
            if acts.has(key):
                raise acts[key].error(
                    "a prismatic leg's moving part is inertia on its coordinate only; give"
                    " 'inertia' (its moving mass, kg)"
                )
    actuators = lm.Actuators(
        inertia=_per_chain(acts.get("inertia", 0.0), n),
        mass=_per_chain(acts.get("mass", 0.0), n),
        centre=_per_chain(acts.get("centre", 0.0), n),
        rotor=_per_chain(acts.get("rotor", 0.0), n),
        gear=_per_chain(acts.get("gear", defaults("dynamics.actuators")["gear"]), n, positive=True),
        rod_mass=_per_chain(
            block.get("rods", {}).mapping(keys("dynamics.rods")).get("mass", 0.0), n
        ),
    )
    bodies = [_body(block.get("platform", {}), mechanism)]
    wrench = None
    if payload is not None:
        payload.mapping(_PAYLOAD)
        bodies.append(_body(payload, mechanism, _PAYLOAD))
        if payload.has("wrench"):
            wrench = _wrench(payload["wrench"], mechanism)
    return lm.build_model(mechanism, actuators, bodies, gravity, wrench)


def _per_chain(f: Field, n: int, positive: bool = False) -> np.ndarray:
    values = f.vector(n) if isinstance(f.value, list) else np.full(n, f.number())
    for i, x in enumerate(values):
        bad = x <= 0 if positive else x < 0
        if bad:
            where = f[i] if isinstance(f.value, list) else f
            raise where.error(f"expected a {'positive' if positive else 'non-negative'} number,"
                              f" got {x:g}")  # fmt: skip
    return values


def _body(f: Field, mechanism, allowed=_BODY) -> lm.Body:
    from sccli.dynamics import model as lm

    f.mapping(allowed)
    dim = mechanism.legs.base.shape[1]
    mass = f.get("mass", 0.0).number()
    if mass < 0:
        raise f["mass"].error(f"expected a non-negative mass, got {mass:g}")
    centre = f["centre"].vector(dim) if f.has("centre") else np.zeros(dim)
    inertia = np.zeros((3, 3))
    if f.has("inertia"):
        inertia = _inertia(f["inertia"], mechanism.platform.name)
    return lm.Body(mass, np.pad(centre, (0, 3 - dim)), inertia)


def _inertia(f: Field, platform: str) -> np.ndarray:
    """A platform inertia about the centre as a 3 x 3 matrix (planar: about z)."""
    if platform.startswith("point"):
        raise f.error("a point platform only translates; it has no rotational inertia")
    if platform == "planar_pose":
        x = f.number()
        if x < 0:
            raise f.error(f"expected a non-negative inertia, got {x:g}")
        return np.diag([0.0, 0.0, x])
    v = f.value
    if isinstance(v, list) and v and isinstance(v[0], list):
        rows = [f[i].vector(3) for i in range(len(v))]
        if len(rows) != 3:
            raise f.error(f"expected a 3 x 3 matrix, got {len(rows)} rows")
        m = np.array(rows)
    elif isinstance(v, list):
        m = np.diag(f.vector(3))
    else:
        m = np.eye(3) * f.number()
    if not np.allclose(m, m.T) or np.min(np.linalg.eigvalsh(0.5 * (m + m.T))) < -1e-12:
        raise f.error("expected a symmetric positive semi-definite inertia matrix")
    return m


def _wrench(f: Field, mechanism) -> lm.ExternalWrench:
    from sccli.dynamics import model as lm

    f.mapping(_WRENCH)
    platform = mechanism.platform
    dim = mechanism.legs.base.shape[1]
    moments = {"point2": 0, "point3": 0, "planar_pose": 1, "spatial_pose": 3}[platform.name]
    if f.has("moment") and not moments:
        raise f["moment"].error("a point platform only translates; give a force only")
    table = f.has("s")
    knots = f["s"].vector() if table else np.zeros(1)
    if table and (len(knots) < 2 or np.any(np.diff(knots) <= 0)):
        raise f["s"].error("expected two or more strictly increasing values of s")
    k = len(knots)

    def part(key, size):
        if not f.has(key):
            return np.zeros((k, size))
        g = f[key]
        if not table:
            return (g.vector(size) if size > 1 or isinstance(g.value, list)
                    else np.array([g.number()]))[None, :size]  # fmt: skip
        if not isinstance(g.value, list) or len(g.value) != k:
            raise g.error(f"expected {k} values, one per entry of s")
        if size == 1:
            return np.array([[g[i].number()] for i in range(k)])
        return np.array([g[i].vector(size) for i in range(k)])

    values = np.concatenate([part("force", dim), part("moment", moments)], axis=1)
    return lm.ExternalWrench(knots, values)
