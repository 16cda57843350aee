"""Everything about one augmented point ``q = (s, theta)``: what ``scp show`` reports."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core import platform, sc


@dataclass(frozen=True)
class PointReport:
    """The model at one point.

    Attributes
    ----------
    q : ndarray, shape (n+1,)
    pose : ndarray, shape (pose_size,)
    eta, nu : ndarray, shapes (n,), (n+1,)
    jacobian : ndarray, shape (n, n+1)
    modes : ndarray of int, shape (n,)
        Working mode (elbow sign) of each chain.
    passive : ndarray, shape (n,)
        Passive elbow angles (rad).
    point_class : sc.PointClass
        S1-S4 (or regular), from the velocity relation.
    platform_class : sc.PointClass or None
        ``P`` or near-``P`` when ``D_p phi`` (nearly) loses rank there
        (:func:`sccli.core.platform.platform_point`), else None.
    p : float
        The platform measure (smallest singular value of the row-normalised ``D_p phi``).
    near_tol : float
        The near tolerance the classes were decided with.
    """

    q: np.ndarray
    pose: np.ndarray
    eta: np.ndarray
    jacobian: np.ndarray
    nu: np.ndarray
    modes: np.ndarray
    passive: np.ndarray
    point_class: sc.PointClass
    platform_class: sc.PointClass | None
    p: float
    near_tol: float

    def to_dict(self) -> dict:
        pc = self.point_class
        return {
            "s": float(self.q[0]),
            "theta": self.q[1:].tolist(),
            "pose": self.pose.tolist(),
            "eta": self.eta.tolist(),
            "eta_norm": float(np.linalg.norm(self.eta)),
            "jacobian": self.jacobian.tolist(),
            "nu": self.nu.tolist(),
            "modes": [int(m) for m in self.modes],
            "passive": self.passive.tolist(),
            "classification": {
                "kind": pc.kind,
                "relation": pc.relation,
                "near": pc.near,
                "measure": pc.measure,
                "chains": list(pc.chains),
                "measures": pc.values,
            },
            "p": self.p,
            **self._platform(),
        }

    def _platform(self) -> dict:
        pc = self.platform_class
        if pc is None:
            reason = (
                f"D_p phi keeps full rank: p = {self.p:.3g} is at least the near tolerance"
                f" {self.near_tol:g}"
                if np.isfinite(self.p)
                else "p is not finite here"
            )
            if np.isfinite(self.p) and self.p < self.near_tol:
                reason = "nu = 0 here: the point is Type B (see classification), not P"
            return {"platform": None, "platform_reason": reason}
        return {"platform": {
            "kind": pc.kind, "label": pc.label, "near": pc.near, "measure": pc.measure,
            "chains": list(pc.chains), **sc.platform_fields(pc),
        }}  # fmt: skip


def describe_point(mechanism, path, q, tol: float = sc.TOL, near_tol: float = sc.NEAR_TOL):
    """Evaluate and classify the mechanism at ``q``; returns a :class:`PointReport`."""
    q = np.asarray(q, dtype=float)
    lin = sc.linearize(mechanism, path, q)
    pose = path.gamma(q[0])
    return PointReport(
        q=q,
        pose=np.asarray(pose, dtype=float),
        eta=lin.eta,
        jacobian=lin.jacobian(),
        nu=lin.nu(),
        modes=mechanism.modes(pose, q[1:]),
        passive=mechanism.passive(pose, q[1:]),
        point_class=sc.classify_point(lin, tol, near_tol),
        platform_class=platform.platform_point(lin, tol, near_tol),
        p=float(sc.measures(lin).p),
        near_tol=near_tol,
    )
