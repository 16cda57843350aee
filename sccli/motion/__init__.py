"""``scp track`` and ``scp compare``: motion along the path in time.

``controller`` is the closed-loop SC law (eq. 19), ``kernels`` its fast per-point kernels and
``fused`` whole fields in one function, ``integrate`` the integrators, ``profiles`` the
``b(t)`` profiles, ``track`` the run, ``result`` what it returns
(:class:`~sccli.motion.result.TrackResult`), ``samples`` the streamed samples and their
summary, ``passages`` the singular points passed, ``baselines`` and ``compare`` the
resolved-rate and DLS baselines.
"""
