"""Mechanism builders: one per leg model, each serving several platforms.

Leg fields (lengths in metres, angles in radians or strings such as ``"82deg"``):

* ``planar_rotary_rod`` (five-bar on ``point2``, 3-RRR on ``planar_pose``):
  ``base``, ``arm``, ``rod``, ``attach``.
* ``spatial_rotary_rod`` (Delta on ``point3``, HEXA on ``spatial_pose``): ``base``,
  ``axis`` (actuator axis, normalised here), ``zero`` (arm direction at ``theta = 0``;
  its component perpendicular to ``axis`` is used; default: the base point's direction
  from the origin), ``arm``, ``rod``, ``attach``.
* ``prismatic`` (3-RPR on ``planar_pose``, Stewart-Gough 6-UPS on ``spatial_pose``):
  ``base``, ``attach``.

Any point or direction may be a list of numbers or, in cylindrical coordinates about the
z axis, a mapping ``{r: 0.364, angle: 82deg, z: 0.0}`` (``z`` only in 3D, default 0).
``attach`` is the attachment point in platform coordinates (default: the origin).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sccli.mechanisms import (
    Mechanism,
    PlanarPosePlatform,
    PlanarRotaryRod,
    PointPlatform,
    PrismaticLeg,
    SpatialPosePlatform,
    SpatialRotaryRod,
)
from sccli.spec.fields import MIN_LENGTH, Field
from sccli.spec.path_specs import unit
from sccli.spec.registry import BLOCKS, keys

PLATFORMS = {
    "point2": PointPlatform(2),
    "point3": PointPlatform(3),
    "planar_pose": PlanarPosePlatform(),
    "spatial_pose": SpatialPosePlatform(),
}

#: Leg dimension of each platform.
_DIM = {"point2": 2, "point3": 3, "planar_pose": 2, "spatial_pose": 3}


def point(f: Field, dim: int) -> np.ndarray:
    """A point or direction: ``dim`` numbers, or ``{r, angle, z}`` (cylindrical)."""
    if isinstance(f.value, dict):
        f.mapping(("r", "angle", "z") if dim == 3 else ("r", "angle"))
        r, a = f["r"].coordinate(), f["angle"].angle()
        xy = [r * np.cos(a), r * np.sin(a)]
        return np.array(xy + ([f.get("z", 0.0).coordinate()] if dim == 3 else []))
    if not isinstance(f.value, list):
        raise f.error(f"expected a list of {dim} numbers or a mapping {{r, angle}}")
    return f.vector(dim, kind="coordinate")


def _legs(f: Field, platform, fields: tuple[str, ...]) -> list[Field]:
    legs = [leg.mapping(fields) for leg in f["legs"].items()]
    if len(legs) != platform.dof:
        raise f["legs"].error(
            f"{len(legs)} legs given but platform {platform.name} has {platform.dof} degrees"
            f" of freedom; a non-redundant mechanism needs one leg per degree of freedom"
        )
    return legs


def _setup(f: Field, model: str):
    """Validated platform name, leg dimension and leg fields of leg model ``model``."""
    f.mapping(keys(f"mechanism.{model}"))
    platform = next(s for s in BLOCKS[f"mechanism.{model}"] if s.name == "platform")
    kind = f["platform"].choice(platform.values)
    legs = _legs(f, PLATFORMS[kind], keys(f"leg.{model}"))
    return kind, _DIM[kind], legs


def _mechanism(f: Field, name: str, kind: str, model, legs, dim: int) -> Mechanism:
    attach = np.array(
        [point(leg["attach"], dim) if leg.has("attach") else np.zeros(dim) for leg in legs]
    )
    platform = PLATFORMS[kind]
    _check_geometry(f["legs"], kind, model, attach)
    if hasattr(platform, "length"):
        radius = float(np.max(np.linalg.norm(attach, axis=1)))
        platform = dataclasses.replace(platform, length=radius if radius > 0 else 1.0)
    return Mechanism(
        name=name,
        description=f.get("description", "").string(),
        platform=platform,
        legs=model,
        attach=attach,
        source=f.get("source", "").string(),
    )


#: Points closer than this fraction of the mechanism's size are the same point.
SAME_POINT = 1e-9


def _check_geometry(f: Field, kind: str, model, attach: np.ndarray) -> None:
    """Refuse, before any computation, a geometry singular in every configuration.

    * a mechanism smaller than :data:`~sccli.spec.fields.MIN_LENGTH` (all points at one);
    * a pose platform whose attachment points all coincide (planar) or lie on one line
      (spatial): the platform can turn about them, ``D_p phi`` is singular everywhere;
    * prismatic legs: two with the same base and attachment (identical constraints), or
      all bases at one point on a pose platform (every leg line through that point).
    """
    base = model.base
    size = max(float(np.max(np.abs(base))), float(np.max(np.abs(attach))))
    if isinstance(model, (PlanarRotaryRod, SpatialRotaryRod)):
        size = max(size, float(np.max(model.arm + model.rod)))
    if size < MIN_LENGTH:
        raise f.error(
            f"every base and attachment point lies within {MIN_LENGTH:g} m of the origin:"
            " the mechanism has no size"
        )
    tol = SAME_POINT * size
    pose = kind in ("planar_pose", "spatial_pose")
    spread = attach - attach.mean(axis=0)
    rank = int(np.sum(np.linalg.svd(spread, compute_uv=False) > tol)) if pose else 0
    if pose and rank < (1 if kind == "planar_pose" else 2):
        where = "at one platform point" if rank == 0 else "on one line"
        raise f.error(
            f"all legs attach {where}: the platform can turn about it in every"
            " configuration (D_p phi is singular everywhere); give distinct 'attach' points"
        )
    if not isinstance(model, PrismaticLeg):
        return
    n = len(base)
    for j in range(n):
        for i in range(j):
            if np.all(np.abs(base[i] - base[j]) <= tol) and np.all(
                np.abs(attach[i] - attach[j]) <= tol
            ):
                raise f[j].error(
                    f"legs {i + 1} and {j + 1} have the same base and attachment: their"
                    " constraints coincide, so the Jacobian is singular everywhere"
                )
    if pose and np.all(np.abs(base - base[0]) <= tol):
        raise f.error(
            "all prismatic legs start at one base point: every leg line passes through it"
            " (D_p phi is singular everywhere); give distinct 'base' points"
        )


def build_planar_rotary_rod(f: Field, name: str) -> Mechanism:
    """Planar rotary arm + rod legs: five-bar (``point2``), 3-RRR (``planar_pose``)."""
    kind, dim, legs = _setup(f, "planar_rotary_rod")
    model = PlanarRotaryRod(
        base=np.array([point(leg["base"], 2) for leg in legs]),
        arm=np.array([leg["arm"].length() for leg in legs]),
        rod=np.array([leg["rod"].length() for leg in legs]),
    )
    return _mechanism(f, name, kind, model, legs, dim)


def build_spatial_rotary_rod(f: Field, name: str) -> Mechanism:
    """Spatial rotary arm + rod legs: Delta (``point3``), HEXA (``spatial_pose``)."""
    kind, dim, legs = _setup(f, "spatial_rotary_rod")
    base, axis, zero = [], [], []
    for leg in legs:
        b = point(leg["base"], 3)
        u = unit(leg["axis"], point(leg["axis"], 3), "the actuator axis")
        e0 = point(leg["zero"], 3) if leg.has("zero") else b
        where = leg["zero"] if leg.has("zero") else leg
        e0 = e0 - (e0 @ u) * u
        if np.linalg.norm(e0) < 1e-9:
            raise where.error(
                "the arm's zero direction must not be parallel to the actuator axis"
                + ("" if leg.has("zero") else " (give 'zero'; the default is the base direction)")
            )
        base.append(b)
        axis.append(u)
        zero.append(e0 / np.linalg.norm(e0))
    model = SpatialRotaryRod(
        base=np.array(base),
        axis=np.array(axis),
        zero=np.array(zero),
        arm=np.array([leg["arm"].length() for leg in legs]),
        rod=np.array([leg["rod"].length() for leg in legs]),
    )
    return _mechanism(f, name, kind, model, legs, dim)


def build_prismatic(f: Field, name: str) -> Mechanism:
    """Prismatic legs: 3-RPR (``planar_pose``), Stewart-Gough 6-UPS (``spatial_pose``)."""
    kind, dim, legs = _setup(f, "prismatic")
    model = PrismaticLeg(base=np.array([point(leg["base"], dim) for leg in legs]))
    return _mechanism(f, name, kind, model, legs, dim)
