"""The lumped inertial model of a parallel mechanism and its energies and wrenches.

Bodies (all SI units):

* each actuator ``i`` carries an effective inertia ``J_i`` on its coordinate: for a rotary
  arm ``J_i = I_arm,i + N_i^2 I_rotor,i + m_elbow,i l_i^2`` (arm inertia about the motor
  axis, rotor inertia through the gear ratio ``N_i``, the rod's elbow share at the arm's
  end); for a prismatic leg ``J_i = m_moving,i + N_i^2 I_rotor,i`` (kg, ``N_i`` in rad/m);
* gravity acts on each rotary arm through the first moment ``k_i = m_arm,i c_i +
  m_elbow,i l_i`` (arm mass at its centre ``c_i`` from the axis, elbow mass at ``l_i``);
  a prismatic leg's moving part is modelled as inertia on the coordinate only;
* each rod's mass is split in half between its ends (the usual lumped split): the elbow
  share rides on the arm, the platform share is a point mass at the attachment point
  (a prismatic leg's base share does not move);
* the platform, the payload and the rods' platform shares make one rigid body of mass
  ``M``, centre ``c`` (platform coordinates) and inertia ``I_c`` about that centre.

Planar mechanisms are lifted into space (``z = 0``, rotations about ``z``) so that one set
of rigid-body formulas serves every platform; a point platform only translates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core import rotations

#: The rods' share at the elbow (the rest sits at the platform's attachment point).
ROD_ELBOW_SHARE = 0.5


@dataclass(frozen=True)
class Body:
    """A rigid body: mass (kg), centre (platform coordinates, m), inertia about the centre.

    Attributes
    ----------
    mass : float
    centre : ndarray, shape (3,)
    inertia : ndarray, shape (3, 3)
        About the centre, in platform coordinates (kg m^2).
    """

    mass: float
    centre: np.ndarray
    inertia: np.ndarray

    @staticmethod
    def point(mass: float, at) -> Body:
        return Body(float(mass), _lift(np.asarray(at, dtype=float)), np.zeros((3, 3)))

    def scaled(self, factor: float) -> Body:
        return Body(self.mass * factor, self.centre, self.inertia * factor)


def combine(bodies) -> Body:
    """One rigid body of several (parallel-axis theorem)."""
    bodies = [b for b in bodies if b.mass > 0 or np.any(b.inertia)]
    mass = sum(b.mass for b in bodies)
    if mass <= 0:
        return Body(0.0, np.zeros(3), sum((b.inertia for b in bodies), np.zeros((3, 3))))
    centre = sum(b.mass * b.centre for b in bodies) / mass
    inertia = np.zeros((3, 3))
    for b in bodies:
        d = b.centre - centre
        inertia = inertia + b.inertia + b.mass * (d @ d * np.eye(3) - np.outer(d, d))
    return Body(mass, centre, inertia)


@dataclass(frozen=True)
class Actuators:
    """Per-chain actuator data, arrays of shape ``(n,)``.

    Attributes
    ----------
    inertia : arm inertia about the motor axis (kg m^2) or a prismatic leg's moving mass (kg)
    mass, centre : arm mass (kg) and its centre's distance from the motor axis (m)
    rotor, gear : rotor inertia (kg m^2) and gear ratio (motor turns per actuator unit)
    rod_mass : each rod's (or leg's) mass (kg)
    """

    inertia: np.ndarray
    mass: np.ndarray
    centre: np.ndarray
    rotor: np.ndarray
    gear: np.ndarray
    rod_mass: np.ndarray

    def scaled(self, factor: float) -> Actuators:
        return Actuators(self.inertia * factor, self.mass * factor, self.centre,
                         self.rotor * factor, self.gear, self.rod_mass * factor)  # fmt: skip


@dataclass(frozen=True)
class ExternalWrench:
    """A wrench on the platform (twist coordinates), constant or piecewise linear in ``s``.

    Attributes
    ----------
    knots : ndarray, shape (k,)
        Increasing ``s`` values (one knot: constant); held constant beyond the ends.
    values : ndarray, shape (k, dof)
    """

    knots: np.ndarray
    values: np.ndarray

    @staticmethod
    def zero(dof: int) -> ExternalWrench:
        return ExternalWrench(np.zeros(1), np.zeros((1, dof)))

    def __call__(self, s) -> np.ndarray:
        """Wrench at ``s``, shape ``(..., dof)``."""
        s = np.asarray(s, dtype=float)
        if len(self.knots) == 1:
            return np.broadcast_to(self.values[0], s.shape + self.values.shape[1:]).copy()
        cols = [np.interp(s, self.knots, self.values[:, j]) for j in range(self.values.shape[1])]
        return np.stack(cols, axis=-1)


@dataclass(frozen=True)
class LumpedModel:
    """Everything the torques need beyond the kinematics.

    Attributes
    ----------
    actuators : Actuators
    platform : Body
        Platform, payload and the rods' platform shares, combined.
    gravity : ndarray, shape (3,)
        Gravity acceleration (m/s^2), lifted to space for planar mechanisms.
    wrench : ExternalWrench
    """

    actuators: Actuators
    platform: Body
    gravity: np.ndarray
    wrench: ExternalWrench

    def scaled(self, factor: float) -> LumpedModel:
        """All masses and inertias times ``factor`` (gravity and the external wrench kept)."""
        return LumpedModel(self.actuators.scaled(factor), self.platform.scaled(factor),
                           self.gravity, self.wrench)  # fmt: skip


def build_model(mechanism, actuators: Actuators, bodies, gravity, wrench=None) -> LumpedModel:
    """A :class:`LumpedModel`: the platform ``bodies`` and the rods' platform shares, combined."""
    share = actuators.rod_mass * (1.0 - _elbow_share(mechanism))
    ends = [Body.point(m, a) for m, a in zip(share, mechanism.attach, strict=True)]
    wrench = wrench or ExternalWrench.zero(mechanism.platform.dof)
    return LumpedModel(actuators, combine(list(bodies) + ends), _lift(np.asarray(gravity, float)),
                       wrench)  # fmt: skip


def _elbow_share(mechanism) -> float:
    return ROD_ELBOW_SHARE if mechanism.kind in ARM_DIRECTIONS else 0.0


# -- actuators: effective inertia and gravity ------------------------------------------------


def effective_inertia(mechanism, model: LumpedModel) -> np.ndarray:
    """``J_i`` on each actuator coordinate, shape ``(n,)`` (module docstring)."""
    a = model.actuators
    j = a.inertia + a.gear**2 * a.rotor
    if mechanism.kind in ARM_DIRECTIONS:
        j = j + _elbow_share(mechanism) * a.rod_mass * mechanism.legs.arm**2
    return j


def first_moment(mechanism, model: LumpedModel) -> np.ndarray:
    """``k_i = m_arm c + m_elbow l`` (kg m) of each rotary arm; zeros for prismatic legs."""
    a = model.actuators
    if mechanism.kind not in ARM_DIRECTIONS:
        return np.zeros(mechanism.n)
    return a.mass * a.centre + _elbow_share(mechanism) * a.rod_mass * mechanism.legs.arm


def _planar_arm(legs, theta):
    theta = np.asarray(theta, dtype=float)
    z = np.zeros_like(theta)
    e = np.stack([np.cos(theta), np.sin(theta), z], axis=-1)
    de = np.stack([-np.sin(theta), np.cos(theta), z], axis=-1)
    return e, de


def _spatial_arm(legs, theta):
    e = legs.arm_direction(theta)
    return e, np.cross(legs.axis, e)


#: Unit arm direction ``e_i`` and ``de_i/dtheta_i``, lifted to space, ``(..., n, 3)`` each.
ARM_DIRECTIONS = {"planar_rotary_rod": _planar_arm, "spatial_rotary_rod": _spatial_arm}


def arm_gravity_torque(mechanism, model: LumpedModel, theta) -> np.ndarray:
    """Torque of gravity on each arm, ``k_i g . de_i/dtheta_i``, shape ``(..., n)``."""
    theta = np.asarray(theta, dtype=float)
    if mechanism.kind not in ARM_DIRECTIONS:
        return np.zeros_like(theta)
    _, de = ARM_DIRECTIONS[mechanism.kind](mechanism.legs, theta)
    return first_moment(mechanism, model) * (de @ model.gravity)


def arm_potential(mechanism, model: LumpedModel, theta) -> np.ndarray:
    """Gravity potential of the arms, ``-sum_i k_i g . e_i`` (J), shape ``(...)``."""
    theta = np.asarray(theta, dtype=float)
    if mechanism.kind not in ARM_DIRECTIONS:
        return np.zeros(theta.shape[:-1])
    e, _ = ARM_DIRECTIONS[mechanism.kind](mechanism.legs, theta)
    return -np.sum(first_moment(mechanism, model) * (e @ model.gravity), axis=-1)


# -- the platform: lifting pose and twist to space ------------------------------------------


@dataclass(frozen=True)
class Frame:
    """Platform pose and motion in space: origin ``p``, rotation ``R``, ``(v, omega)``, rates.

    All arrays have leading batch axes; vectors ``(..., 3)``, ``R`` ``(..., 3, 3)``.
    """

    p: np.ndarray
    R: np.ndarray
    v: np.ndarray
    omega: np.ndarray
    a: np.ndarray
    alpha: np.ndarray


def _lift(x: np.ndarray) -> np.ndarray:
    """Pad the last axis with zeros to length 3 (planar vectors into space)."""
    pad = [(0, 0)] * (x.ndim - 1) + [(0, 3 - x.shape[-1])]
    return np.pad(x, pad)


def _point_frame(platform, pose, twist, rate):
    pose = np.asarray(pose, dtype=float)
    R = np.broadcast_to(np.eye(3), pose.shape[:-1] + (3, 3))
    zero = np.zeros(pose.shape[:-1] + (3,))
    return Frame(_lift(pose), R, _lift(twist), zero, _lift(rate), zero)


def _planar_frame(platform, pose, twist, rate):
    pose = np.asarray(pose, dtype=float)
    c, s = np.cos(pose[..., 2]), np.sin(pose[..., 2])
    z, o = np.zeros_like(c), np.ones_like(c)
    R = np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)
    zpad = np.zeros(pose.shape[:-1] + (2,))
    omega = np.concatenate([zpad, twist[..., 2:3]], axis=-1)
    alpha = np.concatenate([zpad, rate[..., 2:3]], axis=-1)
    return Frame(_lift(pose[..., :2]), R, _lift(twist[..., :2]), omega, _lift(rate[..., :2]),
                 alpha)  # fmt: skip


def _spatial_frame(platform, pose, twist, rate):
    pose = np.asarray(pose, dtype=float)
    R = rotations.matrix(pose[..., 3:])
    return Frame(pose[..., :3], R, twist[..., :3], twist[..., 3:], rate[..., :3], rate[..., 3:])


#: ``Frame`` of a platform's pose, twist and twist rate, by platform name.
FRAMES = {
    "point2": _point_frame,
    "point3": _point_frame,
    "planar_pose": _planar_frame,
    "spatial_pose": _spatial_frame,
}

#: Which of the spatial (force, moment) components the twist coordinates hold.
WRENCH_PARTS = {
    "point2": [0, 1],
    "point3": [0, 1, 2],
    "planar_pose": [0, 1, 5],
    "spatial_pose": [0, 1, 2, 3, 4, 5],
}


def frame(platform, pose, twist, rate) -> Frame:
    return FRAMES[platform.name](platform, pose, np.asarray(twist, float), np.asarray(rate, float))


def to_twist_coordinates(platform, force: np.ndarray, moment: np.ndarray) -> np.ndarray:
    """A spatial wrench ``(force, moment about the origin)`` in the platform's twist coordinates."""
    return np.concatenate([force, moment], axis=-1)[..., WRENCH_PARTS[platform.name]]


@dataclass(frozen=True)
class PlatformState:
    """Inertial and gravity wrench, kinetic and potential energy of the platform body."""

    inertial: np.ndarray
    gravity: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray


def platform_state(platform, body: Body, g: np.ndarray, f: Frame) -> PlatformState:
    """Newton-Euler for the platform body, in twist coordinates.

    With ``rho = R c`` and ``I = R I_c R^T``: ``F = M (a + alpha x rho + omega x (omega x
    rho))``, ``N = I alpha + omega x I omega + rho x F`` (about the origin); gravity ``(M g,
    rho x M g)``; ``T = 1/2 M |v + omega x rho|^2 + 1/2 omega . I omega``, ``V = -M g . (p +
    rho)``. The inertial wrench's power is ``dT/dt``.
    """
    rho = np.einsum("...ij,j->...i", f.R, body.centre)
    inertia = np.einsum("...ij,jk,...lk->...il", f.R, body.inertia, f.R)
    iw = np.einsum("...ij,...j->...i", inertia, f.omega)
    ia = np.einsum("...ij,...j->...i", inertia, f.alpha)
    acc = f.a + np.cross(f.alpha, rho) + np.cross(f.omega, np.cross(f.omega, rho))
    force = body.mass * acc
    moment = ia + np.cross(f.omega, iw) + np.cross(rho, force)
    weight = body.mass * np.broadcast_to(g, rho.shape)
    vc = f.v + np.cross(f.omega, rho)
    kinetic = 0.5 * body.mass * np.sum(vc * vc, axis=-1) + 0.5 * np.sum(f.omega * iw, axis=-1)
    potential = -body.mass * ((f.p + rho) @ g)
    return PlatformState(
        to_twist_coordinates(platform, force, moment),
        to_twist_coordinates(platform, weight, np.cross(rho, weight)),
        kinetic,
        potential,
    )
