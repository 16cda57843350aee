"""Compiled (numba) kernels for the inner loops of ``track`` and ``classify``.

The pure-numpy / plain-float code of :mod:`sccli.motion` and :mod:`sccli.curve` stays the
reference and the fallback; the compiled code repeats it operation for operation, for every
built-in leg model (planar and spatial rotary arm + rod, prismatic) on point and pose
platforms along a translating path (a line at constant orientation). Other mechanisms and paths
(equations, arcs, splines, turning platforms) keep the numpy path.

Compiling costs seconds once per machine (``cache=True`` keeps the machine code in
``__pycache__``), and importing numba costs a few tenths of a second per process, so the
compiled path is used only where it wins (:func:`use_compiled`). ``SCCLI_KERNELS`` overrides
the choice: ``numpy`` (never), ``numba`` (always where covered), ``auto`` (the default).
"""

from sccli.kernels.policy import available, use_compiled

__all__ = ["available", "use_compiled"]
