"""Everything about one augmented point ``q = (s, theta)``: what ``scp show`` reports."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core import sc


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
    """

    q: np.ndarray
    pose: np.ndarray
    eta: np.ndarray
    jacobian: np.ndarray
    nu: np.ndarray
    modes: np.ndarray
    passive: np.ndarray
    point_class: sc.PointClass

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
        }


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
    )
