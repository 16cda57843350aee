"""numba-compiled inner loops on the arrays of :mod:`sccli.kernels.model`, by what they serve:

* :mod:`~sccli.kernels.compiled.field` - the SC field (eq. 19) and the RK4 loop of ``track``;
* :mod:`~sccli.kernels.compiled.correct` - the Newton correctors of ``classify``'s tracer;
* :mod:`~sccli.kernels.compiled.linear` - the linearization of :func:`sccli.core.sc.linearize`;
* :mod:`~sccli.kernels.compiled.measure` - the measures of :func:`sccli.core.sc.measures`;
* :mod:`~sccli.kernels.compiled.jacobi` - the platform measure's smallest singular value;
* :mod:`~sccli.kernels.compiled.linalg` - Gaussian elimination (solve, determinant);
* :mod:`~sccli.kernels.compiled.locate` - Brent's location loops of :mod:`sccli.core.locate`;
* :mod:`~sccli.kernels.compiled.samples` - a run's samples evaluated in one pass;
* :mod:`~sccli.kernels.compiled.text` - the ``%.15g`` rows of ``trajectory.csv`` (imported
  by the CSV writer alone, where it pays: :mod:`sccli.report.trajectory`).

Importing this package imports numba and compiles nothing; the functions compile on first
call (``cache=True``: once per machine, then loaded from ``__pycache__``).
"""

from sccli.kernels.compiled.correct import bordered_newton, newton, residual
from sccli.kernels.compiled.field import (
    DIVISION,
    DOMAIN,
    NONFINITE,
    OK,
    STOPPED,
    finite,
    point,
    profile,
    profiles,
    rate,
    rates,
    rk4,
    smoothstep5,
)
from sccli.kernels.compiled.linalg import determinant, solve
from sccli.kernels.compiled.linear import evaluate_one, linearize, linearize_one
from sccli.kernels.compiled.measure import (
    measures_diagonal,
    measures_one,
    null_space_one,
    platform,
    platform_one,
    sigma_min,
    sigma_min_diagonal,
)

__all__ = [
    "DIVISION", "DOMAIN", "NONFINITE", "OK", "STOPPED", "bordered_newton", "determinant",
    "evaluate_one",
    "finite", "linearize", "linearize_one", "measures_diagonal", "measures_one", "newton",
    "null_space_one", "platform", "platform_one", "point", "profile", "profiles", "rate",
    "rates", "residual", "rk4", "solve", "sigma_min", "sigma_min_diagonal", "smoothstep5",
]  # fmt: skip
