"""The branch graph: the path-induced curve continued past every Type B point.

:func:`branch_graph` starts from an ordinary :func:`sccli.curve.classify.classify` result.
Every trace that stalls at a Type B point gives a node; its branch structure comes from
:func:`sccli.branches.local.branch_point`. Along every half-branch not yet travelled the curve
is traced again, by the same tracer and the same event tests as ``classify``
(:func:`sccli.curve.classify._trace`), from a point :data:`sccli.branches.local.OFFSET` away
from the node along the half-branch's tangent. A trace that stalls again gives (or returns
to) a node; one that ends otherwise (``max_arc``, ``left_s_range``, ``closed``, ``failed``)
gives an end node. The work is bounded by ``max_points`` Type B nodes and ``max_arc`` per
edge: a Type B point found beyond the limit is an end node with status ``branch_limit``.

The classify start is traced both ways (a one-way classify result gets its other side here),
so the start is a node and no edge passes through it.

Nodes: ``start`` (the classify start), ``type_b`` (with its :class:`BranchPoint`), ``end``.
Edges: pieces of curve between nodes, with their samples, their events (the Type B points at
their ends are the nodes, not events) and the working modes at both ends.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sccli.branches.local import OFFSET, BranchPoint, branch_point
from sccli.curve.classify import ClassifyResult, Settings, _trace
from sccli.curve.events import merge
from sccli.curve.stops import periods
from sccli.curve.trace import Curve

#: Default limit on the number of Type B nodes of one graph.
MAX_POINTS = 8
#: Two Type B points closer than this (relative to the length scale) are one node.
SAME_POINT = 1e-6


@dataclass
class Node:
    """A node of the branch graph (see the module docstring)."""

    index: int
    kind: str
    q: np.ndarray
    status: str = ""
    point: BranchPoint | None = None
    used: set = field(default_factory=set)

    def to_dict(self) -> dict:
        out = {"index": self.index + 1, "kind": self.kind, "s": float(self.q[0]),
               "theta": [float(x) for x in self.q[1:]], "status": self.status}  # fmt: skip
        if self.point is not None:
            out["structure"] = self.point.to_dict()
        return out


@dataclass(frozen=True)
class Edge:
    """A piece of the curve between two nodes.

    Attributes
    ----------
    start, end : int
        Node indices (0-based).
    start_half, end_half : tuple (branch, sign) or None
        The half-branch of a Type B node the edge leaves along, or arrives along.
    q : ndarray, shape (N, n+1)
    arc : ndarray, shape (N,)
        Arc length from the edge's start (scaled, as in classify).
    events : list of Event
    modes : tuple of ndarray
        Working modes at the first and the last sample away from the nodes.
    status, message : str
        How the trace of the edge ended.
    """

    index: int
    start: int
    end: int
    start_half: tuple | None
    end_half: tuple | None
    q: np.ndarray
    arc: np.ndarray
    events: list
    modes: tuple
    status: str
    message: str

    def to_dict(self) -> dict:
        def half(h):
            return None if h is None else {"branch": h[0] + 1, "sign": h[1]}

        return {
            "index": self.index + 1,
            "from": self.start + 1,
            "to": self.end + 1,
            "from_half_branch": half(self.start_half),
            "to_half_branch": half(self.end_half),
            "arc": float(self.arc[-1]) if len(self.arc) else 0.0,
            "s_range": [float(self.q[:, 0].min()), float(self.q[:, 0].max())],
            "modes": {
                "start": [int(m) for m in self.modes[0]],
                "end": [int(m) for m in self.modes[1]],
            },  # fmt: skip
            "status": self.status,
            "message": self.message,
            "events": [{"index": i + 1, **e.to_dict()} for i, e in enumerate(self.events)],
        }


@dataclass(frozen=True)
class BranchGraph:
    """Result of :func:`branch_graph`: nodes, edges, a status and a message.

    ``status``: ``complete`` (every half-branch of every Type B node traced), ``truncated``
    (the ``max_points`` limit stopped it) or ``failed`` (a trace failed).
    """

    nodes: list
    edges: list
    status: str
    message: str

    @property
    def points(self) -> list:
        return [n for n in self.nodes if n.kind == "type_b"]

    def to_dict(self) -> dict:
        return {
            "status": self.status,
            "message": self.message,
            "nodes": [n.to_dict() for n in self.nodes],
            "edges": [e.to_dict() for e in self.edges],
        }


def branch_graph(mechanism, path, result: ClassifyResult, settings: Settings | None = None,
                 max_points: int = MAX_POINTS) -> BranchGraph:  # fmt: skip
    """Continue the classified curve past every Type B point along every half-branch.

    Parameters
    ----------
    mechanism, path
    result : ClassifyResult
        The ordinary classification (its traces are the first edges).
    settings : Settings
        ``max_arc`` bounds each edge; tolerances as in classify.
    max_points : int
        Largest number of Type B nodes.

    Returns
    -------
    BranchGraph
    """
    st = settings or result.settings
    curve = Curve(mechanism, path, result.q_start)
    builder = _Builder(curve, st, max_points)
    start = builder.add("start", result.q_start)
    for piece in _classify_pieces(result):
        q, arc, events, term = piece
        builder.edge(start, None, q, arc, events, term.status, term.message, term.q)
    ends = [t.status for t in result.terminations]
    if len(ends) == 1 and ends[0] not in ("closed", "failed"):
        # the start lies inside an edge: trace the other way too, so no edge passes it
        back = -(result.terminations[0].direction or 1)
        samples, events, term = _trace(curve, curve.to_u(result.q_start), back, st, 1)
        builder.edge(start, None, np.array([p.q for p in samples]),
                     np.abs([p.arc for p in samples]), events, term.status, term.message,
                     term.q)  # fmt: skip
    while builder.queue:
        node, half = builder.queue.pop(0)
        samples, events, term = _trace(curve, half.start_u, 1, st, 1, toward=half.tangent_u)
        q = np.vstack([node.q, [p.q for p in samples]]) if samples else node.q[None]
        arc = np.concatenate([[0.0], OFFSET * curve.length + np.abs([p.arc for p in samples])])
        builder.edge(node, (half.branch, half.sign), q, arc, events, term.status, term.message,
                     term.q)  # fmt: skip
    failed = any(e.status == "failed" for e in builder.edges)
    status = "failed" if failed else ("truncated" if builder.truncated else "complete")
    points = len([n for n in builder.nodes if n.kind == "type_b"])
    msg = f"{points} Type B point(s), {len(builder.edges)} edge(s)"
    if builder.truncated:
        msg += f"; stopped at the limit of {max_points} branch points"
    return BranchGraph(builder.nodes, builder.edges, status, msg)


def _classify_pieces(result: ClassifyResult):
    """The classify traces as ``(q, arc, events, termination)``, each from the start.

    The first trace has arc length ``>= 0``, a second (``direction: both``) ``<= 0``.
    """
    arc = np.asarray(result.curve.arc)
    q = np.asarray(result.curve.q)
    for k, term in enumerate(result.terminations):
        side = arc >= 0 if k == 0 else arc <= 0
        order = np.argsort(np.abs(arc[side]), kind="stable")
        events = [e for e in result.events if (e.arc >= 0) == (k == 0)]
        yield q[side][order], np.abs(arc[side])[order], events, term


class _Builder:
    def __init__(self, curve: Curve, st: Settings, max_points: int):
        self.curve, self.st, self.max_points = curve, st, max_points
        self.nodes: list[Node] = []
        self.edges: list[Edge] = []
        self.queue: list = []
        self.truncated = False
        self.period = periods(curve)

    def add(self, kind, q, status="", point=None) -> Node:
        node = Node(len(self.nodes), kind, np.asarray(q, dtype=float), status, point)
        self.nodes.append(node)
        return node

    def find(self, q) -> Node | None:
        u = self.curve.to_u(q)
        for node in self.nodes:
            if node.kind != "type_b":
                continue
            d = u - self.curve.to_u(node.q)
            finite = np.isfinite(self.period)
            d[finite] -= self.period[finite] * np.round(d[finite] / self.period[finite])
            if np.linalg.norm(d) <= SAME_POINT * self.curve.length:
                return node
        return None

    def type_b(self, q, status) -> Node:
        node = self.find(q)
        if node is not None:
            return node
        if len([n for n in self.nodes if n.kind == "type_b"]) >= self.max_points:
            self.truncated = True
            return self.add("end", q, "branch_limit")
        bp = branch_point(self.curve, self.curve.to_u(q), self.st.tol)
        node = self.add("type_b", bp.q, status, bp)
        for half in bp.half:
            if half.ok:
                self.queue.append((node, half))
        return node

    def edge(self, start: Node, start_half, q, arc, events, status, message, q_end) -> None:
        if status == "stalled":
            end = self.type_b(q_end, status)
        elif status == "closed":
            end = start
        else:
            end = self.add("end", q_end, status)
        end_half = None
        if end.point is not None and len(q) >= 2:
            end_half = self._arrival(end, q)
            self.queue = [(n, h) for n, h in self.queue
                          if not (n is end and (h.branch, h.sign) == end_half)]  # fmt: skip
        if start_half is not None:
            start.used.add(start_half)
        if end_half is not None:
            end.used.add(end_half)
        kept = [e for e in events if not self._at_node(e, end)]
        kept = merge(kept, self.curve.length, self.st.near_tol)
        mech, path = self.curve.mechanism, self.curve.path
        inner = q[1:-1] if len(q) > 2 else q
        modes = tuple(np.asarray(mech.modes(path.gamma(p[0]), p[1:]), dtype=int)
                      for p in (inner[0], inner[-1]))  # fmt: skip
        self.edges.append(
            Edge(
                len(self.edges),
                start.index,
                end.index,
                start_half,
                end_half,
                np.asarray(q),
                np.asarray(arc),
                kept,
                modes,
                status,
                message,
            )
        )

    def _arrival(self, node: Node, q: np.ndarray):
        """The half-branch of ``node`` an edge arrives along: the one leaving towards where the
        edge came from (largest cosine with the last chord reversed)."""
        back = self.curve.to_u(q[-2]) - self.curve.to_u(node.q)
        finite = np.isfinite(self.period)
        back[finite] -= self.period[finite] * np.round(back[finite] / self.period[finite])
        back /= max(float(np.linalg.norm(back)), 1e-300)
        best = max(node.point.half, key=lambda h: float(h.tangent_u @ back))
        return best.branch, best.sign

    def _at_node(self, event, node: Node) -> bool:
        if node.point is None or event.near or event.relation != "B":
            return False
        return self.find(event.q) is node
