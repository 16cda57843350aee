"""``scp track`` and ``scp compare``: motion along the path in time.

``controller`` is the closed-loop SC law (eq. 19), ``kernels`` its fast per-point kernels,
``integrate`` the integrators, ``profiles`` the ``b(t)`` profiles, ``track`` the run and its
:class:`~sccli.motion.track.TrackResult`, ``passages`` the singular points passed,
``baselines`` and ``compare`` the resolved-rate and DLS baselines.
"""
