"""Classify or track many scenarios in one call (what ``scp sweep`` runs).

Results equal one-by-one runs of :func:`sccli.curve.classify.classify` and
:func:`sccli.motion.track.track`; a case that raises becomes an :class:`Outcome` with exit code 3
and never stops the batch. Scenarios are duck-typed: any object with ``name``, ``mechanism``,
``path``, ``q0``, ``classify_options`` (keyword arguments of
:class:`sccli.curve.classify.Settings`), ``track_settings`` (a ``RunSettings``) and
``tolerances`` (``(tol, near_tol)``) will do.
"""

from sccli.batch.core import Outcome, classify_many, track_many

__all__ = ["Outcome", "classify_many", "track_many"]
