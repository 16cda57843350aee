"""numba-compiled inner loops on the arrays of :mod:`sccli.kernels.model`.

Each function repeats, operation for operation, a float kernel of :mod:`sccli.motion` (the
SC field of :mod:`sccli.motion.controller` with the translating kernels of
:mod:`sccli.motion.kernels`, the RK4 step of :mod:`sccli.motion.integrate`, the profiles of
:mod:`sccli.motion.profiles`), so both give the same numbers up to the order of a few
additions. Errors cannot be raised from inside the loop as Python does, so they come back as
codes (:data:`OK`, :data:`DIVISION`, :data:`DOMAIN`, :data:`NONFINITE`, :data:`STOPPED`).

Importing this module imports numba and compiles nothing; the functions compile on first
call (``cache=True``: once per machine, then loaded from ``__pycache__``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sccli.kernels.model import ARM, HALF_ROD2, POSE, PRISMATIC

OK, DIVISION, DOMAIN, NONFINITE, STOPPED = 0, 1, 2, 3, 4


@njit(cache=True, inline="always")
def point(chains, u, q, eta, js, d):
    """``eta``, ``j_s`` and the diagonal of ``D_theta phi`` at ``q = (s, theta)`` (in place;
    elements indexed directly, no array views: this is the RK4 loop's innermost call)."""
    s = q[0]
    for i in range(chains.shape[0]):
        th = q[1 + i]
        if chains[i, PRISMATIC] != 0.0:
            rx = chains[i, 0] + s * u[0]
            ry = chains[i, 1] + s * u[1]
            rz = chains[i, 2] + s * u[2]
            eta[i] = 0.5 * (rx * rx + ry * ry + rz * rz - th * th)
            js[i] = rx * u[0] + ry * u[1] + rz * u[2]
            d[i] = -th
            continue
        cs, sn = math.cos(th), math.sin(th)
        ex = cs * chains[i, 3] + sn * chains[i, 6]
        ey = cs * chains[i, 4] + sn * chains[i, 7]
        ez = cs * chains[i, 5] + sn * chains[i, 8]
        arm = chains[i, ARM]
        rx = chains[i, 0] + s * u[0] - arm * ex
        ry = chains[i, 1] + s * u[1] - arm * ey
        rz = chains[i, 2] + s * u[2] - arm * ez
        eta[i] = 0.5 * (rx * rx + ry * ry + rz * rz) - chains[i, HALF_ROD2]
        js[i] = rx * u[0] + ry * u[1] + rz * u[2]
        cx, cy, cz = ey * rz - ez * ry, ez * rx - ex * rz, ex * ry - ey * rx
        d[i] = -arm * (chains[i, 9] * cx + chains[i, 10] * cy + chains[i, 11] * cz)


@njit(cache=True, inline="always")
def rate(eta, js, d, gain, b, normalize, work, out):
    """Eq. 19 for diagonal ``J_theta``: ``qdot`` into ``out`` (``min_norm_diagonal``).

    ``work``: scratch, shape ``(5, n + 1)``. Returns :data:`OK` or :data:`DIVISION` (``nu = 0``).
    """
    n = len(d)
    pre, suf, nu, acc, v = 0, 1, 2, 3, 4  # rows of work
    for i in range(n):
        work[v, i] = gain[i] * eta[i]
    work[pre, 0] = 1.0
    work[suf, n] = 1.0
    for i in range(n):
        work[pre, i + 1] = work[pre, i] * d[i]
        work[suf, n - 1 - i] = work[suf, n - i] * d[n - 1 - i]
    nu0 = work[pre, n]
    work[nu, 0] = nu0
    nn = nu0 * nu0
    x0 = 0.0
    for i in range(n):
        p = work[pre, i] * work[suf, i + 1]
        nu_i = -js[i] * p
        work[nu, i + 1] = nu_i
        nn += nu_i * nu_i
        a = p * p * work[v, i]
        work[acc, i] = a
        x0 += js[i] * a
    for i in range(n - 1):
        mid = 1.0
        for k in range(i + 1, n):
            q = work[pre, i] * mid * work[suf, k + 1]
            cross = q * q * (js[k] * work[v, i] - js[i] * work[v, k])
            work[acc, i] += js[k] * cross
            work[acc, k] -= js[i] * cross
            mid *= d[k]
    if nn == 0.0:
        return DIVISION
    inv = 1.0 / nn
    if normalize:
        total = 0.0
        for j in range(n + 1):
            total += work[nu, j] * work[nu, j]
        b = b / math.sqrt(total)
    out[0] = b * nu0 - x0 * inv
    for i in range(n):
        out[i + 1] = b * work[nu, i + 1] - d[i] * work[acc, i] * inv
    return OK


@njit(cache=True, inline="always")
def smoothstep5(x):
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x))


@njit(cache=True, inline="always")
def profile(p, t):
    """``b(t)`` of a packed profile ``p = (kind, sign * value, up, down, duration)``:
    kind 0 constant, 1 quintic (:mod:`sccli.motion.profiles`)."""
    if p[0] == 0.0:
        return p[1]
    r = 1.0
    up, down, duration = p[2], p[3], p[4]
    if up > 0.0 and t < up:
        r = smoothstep5(t / up)
    if down > 0.0 and t > duration - down:
        r = min(r, smoothstep5((duration - t) / down))
    return p[1] * r


@njit(cache=True, inline="always")
def field(chains, u, gain, prof, normalize, t, q, eta, js, d, work, out):
    """The SC field ``f(t, q)`` into ``out``; a code (:data:`DOMAIN` on a non-finite ``q``).
    ``eta, js, d``: scratch, shape ``(n,)``; ``work``: scratch of :func:`rate`."""
    finite = True
    for j in range(len(q)):
        finite = finite and math.isfinite(q[j])
    if not finite:
        return DOMAIN
    point(chains, u, q, eta, js, d)
    return rate(eta, js, d, gain, profile(prof, t), normalize, work, out)


@njit(cache=True)
def rk4(chains, u, gain, prof, normalize, lo, hi, h, k0, buf):
    """RK4 steps ``k0 .. k0 + len(buf) - 2`` from the state ``buf[0]``, writing ``buf[j + 1]``.

    Returns ``(j, code)``: the steps taken and why the run ended (:data:`OK` when all were
    taken; :data:`STOPPED`: ``s`` outside ``[lo, hi]`` at the start of step ``k0 + j``).
    """
    n1 = buf.shape[1]
    h2, h6 = 0.5 * h, h / 6.0
    n = n1 - 1
    eta, js, d = np.zeros(n), np.zeros(n), np.zeros(n)
    work = np.zeros((5, n1))
    s1, s2, s3, s4 = np.zeros(n1), np.zeros(n1), np.zeros(n1), np.zeros(n1)
    y = np.zeros(n1)
    for j in range(buf.shape[0] - 1):
        q = buf[j]
        t = (k0 + j) * h
        code = field(chains, u, gain, prof, normalize, t, q, eta, js, d, work, s1)
        if code != OK:
            return j, code
        if not lo <= q[0] <= hi:
            return j, STOPPED
        for i in range(n1):
            y[i] = q[i] + h2 * s1[i]
        code = field(chains, u, gain, prof, normalize, t + h2, y, eta, js, d, work, s2)
        if code != OK:
            return j, code
        for i in range(n1):
            y[i] = q[i] + h2 * s2[i]
        code = field(chains, u, gain, prof, normalize, t + h2, y, eta, js, d, work, s3)
        if code != OK:
            return j, code
        for i in range(n1):
            y[i] = q[i] + h * s3[i]
        code = field(chains, u, gain, prof, normalize, t + h, y, eta, js, d, work, s4)
        if code != OK:
            return j, code
        total = 0.0
        for i in range(n1):
            buf[j + 1, i] = q[i] + h6 * (s1[i] + 2.0 * (s2[i] + s3[i]) + s4[i])
            total += buf[j + 1, i]
        if not math.isfinite(total):
            return j, NONFINITE
    return buf.shape[0] - 1, OK


@njit(cache=True)
def residual(chains, u, scale, x, eta, jac):
    """``eta`` and ``J_u`` at scaled ``x`` (:meth:`sccli.curve.trace.Curve.residual`), in place."""
    n = chains.shape[0]
    q = x / scale
    js, d = np.empty(n), np.empty(n)
    point(chains, u, q, eta, js, d)
    jac[:, :] = 0.0
    for i in range(n):
        jac[i, 0] = js[i] / scale[0]
        jac[i, i + 1] = d[i] / scale[i + 1]


@njit(cache=True)
def solve(a, b):
    """``a^-1 b`` by Gaussian elimination with partial pivoting (as LAPACK ``gesv``); returns
    ``(x, ok)``, ``ok`` False for an exactly singular ``a``."""
    m = a.shape[0]
    a = a.copy()
    x = b.copy()
    for c in range(m):
        p = c
        for r in range(c + 1, m):
            if abs(a[r, c]) > abs(a[p, c]):
                p = r
        if a[p, c] == 0.0:
            return x, False
        if p != c:
            for k in range(m):
                a[c, k], a[p, k] = a[p, k], a[c, k]
            x[c], x[p] = x[p], x[c]
        for r in range(c + 1, m):
            f = a[r, c] / a[c, c]
            for k in range(c, m):
                a[r, k] -= f * a[c, k]
            x[r] -= f * x[c]
    for c in range(m - 1, -1, -1):
        acc = x[c]
        for k in range(c + 1, m):
            acc -= a[c, k] * x[k]
        x[c] = acc / a[c, c]
    return x, True


@njit(cache=True)
def _norm(v):
    total = 0.0
    for x in v:
        total += x * x
    return math.sqrt(total)


@njit(cache=True)
def _max_abs(v):
    out = 0.0
    for x in v:
        out = max(out, abs(x))
    return out


@njit(cache=True)
def newton(chains, u, scale, x0, max_first, length, xtol, eta_tol, max_newton):
    """Minimum-norm Newton onto ``eta = 0`` (:meth:`sccli.curve.trace.Curve.newton`).

    Returns ``(x, ok, steps, moved)``.
    """
    n = chains.shape[0]
    x = x0.copy()
    eta, jac = np.empty(n), np.empty((n, len(x0)))
    last = np.inf
    for k in range(max_newton):
        residual(chains, u, scale, x, eta, jac)
        if k and last <= 3e-6 * length and _max_abs(eta) <= eta_tol:
            return x, True, k, _norm(x - x0)
        y, ok = solve(jac @ jac.T, eta)
        if not ok:
            return x, False, k, 0.0
        du = -(jac.T @ y)
        size = _norm(du)
        if not math.isfinite(size) or (k == 0 and size > max_first) or size > 2 * last:
            return x, False, k, 0.0
        x += du
        if size <= xtol or (k and size <= 1e-7 * length):
            return x, True, k + 1, _norm(x - x0)
        last = size
    return x, False, max_newton, 0.0


@njit(cache=True)
def bordered_newton(chains, u, scale, x0, normal, length, xtol, eta_tol, iters):
    """Newton onto ``eta = 0`` in the hyperplane through ``x0`` normal to ``normal``
    (:meth:`sccli.curve.trace.Curve.bordered_newton`)."""
    n = chains.shape[0]
    n1 = len(x0)
    x = x0.copy()
    eta, jac = np.empty(n), np.empty((n, n1))
    a, rhs = np.empty((n1, n1)), np.zeros(n1)
    last = np.inf
    for _ in range(iters):
        residual(chains, u, scale, x, eta, jac)
        if last <= 3e-6 * length and _max_abs(eta) <= eta_tol:
            break
        a[:n] = jac
        a[n] = normal
        rhs[:n] = -eta
        du, ok = solve(a, rhs)
        if not ok:
            break
        x += du
        last = _norm(du)
        if last <= xtol or last <= 1e-8 * length:
            break
    return x


@njit(cache=True)
def measures_diagonal(d_pose, tangent, j_s, d_theta, w, scale, theta, s_chain, s, nu):
    """The scale-free measures of :func:`sccli.core.sc.measures` for diagonal ``J_theta`` at
    ``N`` points, into ``theta, s_chain (N, n)`` and ``s, nu (N,)``."""
    n = d_pose.shape[1]
    col_a, col_b = np.empty(n), np.empty(n)
    for k in range(d_pose.shape[0]):
        s[k], nu[k] = _measures_at(
            d_pose[k], tangent[k], j_s[k], d_theta[k], w, scale, theta[k], s_chain[k], col_a,
            col_b,
        )  # fmt: skip


@njit(cache=True)
def _measures_at(d_pose, tangent, j_s, d_theta, w, scale, theta, s_chain, col_a, col_b):
    """:func:`measures_diagonal` at one point: ``theta, s_chain (n,)`` in place, returns the
    ``s`` and ``nu`` measures (``col_a, col_b``: scratch, shape ``(n,)``)."""
    n, dof = d_pose.shape
    speed = 0.0
    for j in range(dof):
        speed += (tangent[j] * w[j]) ** 2
    speed = max(math.sqrt(speed), 1e-300)
    top = 0.0
    for i in range(n):
        row = 0.0
        for j in range(dof):
            row += (d_pose[i, j] / w[j]) ** 2
        row = max(math.sqrt(row), 1e-300)
        js_hat = j_s[i] / (row * speed)
        jt_hat = d_theta[i] / (row * scale[i])
        theta[i] = abs(jt_hat)
        s_chain[i] = abs(js_hat)
        top = max(top, abs(js_hat))
        norm = math.sqrt(1.0 + jt_hat * jt_hat)
        col_b[i] = js_hat / norm
        col_a[i] = jt_hat / norm
    return top, sigma_min_diagonal(col_a, col_b)


@njit(cache=True)
def measures_one(d_pose, tangent, j_s, d_theta, w, scale, out):
    """Every measure of :func:`sccli.core.sc.measures` at one point (diagonal ``J_theta``),
    platform measures included, in one call: ``out (2n + 4,)`` = ``theta (n), s_chain (n),
    s, nu, p, p_det``."""
    n = d_pose.shape[0]
    out[2 * n], out[2 * n + 1] = _measures_at(
        d_pose, tangent, j_s, d_theta, w, scale, out[:n], out[n : 2 * n], np.empty(n),
        np.empty(n),
    )  # fmt: skip
    out[2 * n + 2], out[2 * n + 3] = platform_one(d_pose, w)


@njit(cache=True)
def platform_one(d_pose, w):
    """``(p, p_det)`` of :func:`sccli.core.sc.platform_measures` at one point from the raw
    ``D_p phi (n, dof)`` and the twist weights (the row-normalised, weighted matrix of
    :func:`sccli.core.sc.platform_matrix` is formed here)."""
    n, dof = d_pose.shape
    dp_hat = np.empty((n, dof))
    for i in range(n):
        row = 0.0
        for j in range(dof):
            dp_hat[i, j] = d_pose[i, j] / w[j]
            row += dp_hat[i, j] ** 2
        row = max(math.sqrt(row), 1e-300)
        for j in range(dof):
            dp_hat[i, j] /= row
    return _platform_of(dp_hat)


@njit(cache=True)
def null_space_one(j_s, d, out):
    """:func:`sccli.core.sc.null_space_diagonal` at one point into ``out (n + 1,)``:
    ``nu_0 = prod d_i``, ``nu_i = -j_s,i prod_{j != i} d_j`` (prefix and suffix products)."""
    n = len(d)
    before = np.empty(n)
    acc = 1.0
    for i in range(n):
        before[i] = acc
        acc *= d[i]
    after = 1.0
    for i in range(n - 1, -1, -1):
        others = before[i] * after
        out[i + 1] = -j_s[i] * others
        if i == 0:
            out[0] = others * d[0]  # in numpy's order: (prod_{j != 0} d_j) d_0
        after *= d[i]


@njit(cache=True)
def rates(eta, j_s, d_theta, gain, b, normalize, out):
    """Eq. 19 at ``N`` points (:func:`rate` on each); NaN where ``nu = 0`` exactly."""
    count, n = eta.shape
    work = np.zeros((5, n + 1))
    for k in range(count):
        if rate(eta[k], j_s[k], d_theta[k], gain, b[k], normalize, work, out[k]) != OK:
            out[k, :] = np.nan


@njit(cache=True)
def profiles(p, t, out):
    """``b(t)`` of a packed profile at every ``t`` (:func:`profile`)."""
    for k in range(len(t)):
        out[k] = profile(p, t[k])


@njit(cache=True)
def linearize_one(chains, u, q, eta, js, d, d_pose):
    """:func:`point` at ``q (n+1,)`` into ``eta, js, d (n,)`` (the same formulas, sharing the
    rod vectors), and the rows of ``D_p phi`` on
    the twist into ``d_pose (n, dof)``: the rod vector ``r_i`` (its first ``dof`` components)
    on a point platform, ``(r_i, (R a_i) x r_i)`` on a pose platform (planar: the z component
    of the cross product; :mod:`sccli.mechanisms.platforms`)."""
    dof = d_pose.shape[1]
    s = q[0]
    for i in range(chains.shape[0]):
        c = chains[i]
        th = q[1 + i]
        if c[PRISMATIC] != 0.0:
            rx, ry, rz = c[0] + s * u[0], c[1] + s * u[1], c[2] + s * u[2]
            eta[i] = 0.5 * (rx * rx + ry * ry + rz * rz - th * th)
            d[i] = -th
        else:
            cs, sn = math.cos(th), math.sin(th)
            ex, ey, ez = cs * c[3] + sn * c[6], cs * c[4] + sn * c[7], cs * c[5] + sn * c[8]
            arm = c[ARM]
            rx = c[0] + s * u[0] - arm * ex
            ry = c[1] + s * u[1] - arm * ey
            rz = c[2] + s * u[2] - arm * ez
            eta[i] = 0.5 * (rx * rx + ry * ry + rz * rz) - c[HALF_ROD2]
            cx, cy, cz = ey * rz - ez * ry, ez * rx - ex * rz, ex * ry - ey * rx
            d[i] = -arm * (c[9] * cx + c[10] * cy + c[11] * cz)
        js[i] = rx * u[0] + ry * u[1] + rz * u[2]
        if c[POSE] == 0.0:
            d_pose[i, 0] = rx
            if dof > 1:
                d_pose[i, 1] = ry
            if dof > 2:
                d_pose[i, 2] = rz
            continue
        lx, ly, lz = c[15], c[16], c[17]
        if dof == 3:  # planar pose: (rx, ry, lever x r)
            d_pose[i, 0], d_pose[i, 1] = rx, ry
            d_pose[i, 2] = lx * ry - ly * rx
        else:
            d_pose[i, 0], d_pose[i, 1], d_pose[i, 2] = rx, ry, rz
            d_pose[i, 3] = ly * rz - lz * ry
            d_pose[i, 4] = lz * rx - lx * rz
            d_pose[i, 5] = lx * ry - ly * rx


@njit(cache=True)
def linearize(chains, u, q, eta, js, d, d_pose):
    """:func:`linearize_one` at ``N`` points ``q (N, n+1)``."""
    for k in range(q.shape[0]):
        linearize_one(chains, u, q[k], eta[k], js[k], d[k], d_pose[k])


@njit(cache=True)
def sigma_min_diagonal(a, b):
    """Smallest singular value of ``M = [b | diag(a)]`` (``n x (n+1)``): the square root of
    the smallest eigenvalue of ``M M^T = diag(a^2) + b b^T``.

    With ``d_j = a_j^2``, ``d_1`` the smallest, ``lambda = d_1 + mu`` and ``mu`` the root of
    ``F(mu) = mu (1 + psi(mu)) - b_1^2``, ``psi(mu) = sum_{j != 1} b_j^2 / (d_j - d_1 - mu)``
    in ``[0, delta)`` (``delta`` the next pole): ``F`` is increasing and convex there, so
    Newton from the right of the root (safeguarded by bisection) converges monotonically, and
    ``mu`` has high relative accuracy (no cancellation), like a bidiagonal SVD's.
    """
    n = len(a)
    if n == 2:
        return _sigma_min_2(a[0], a[1], b[0], b[1])
    low = 0
    for j in range(1, n):
        if a[j] * a[j] < a[low] * a[low]:
            low = j
    d1 = a[low] * a[low]
    z1 = b[low] * b[low]
    delta = np.inf  # the next pole: an index with b_j != 0 (others are eigenvalues d_j)
    cap = np.inf  # smallest eigenvalue offset from a deflated index (b_j = 0)
    for j in range(n):
        if j == low:
            continue
        dj = a[j] * a[j] - d1
        if b[j] == 0.0:
            cap = min(cap, dj)
        else:
            delta = min(delta, dj)
    if z1 == 0.0 or delta == 0.0 or cap == 0.0:
        return math.sqrt(d1)
    lo, hi = 0.0, min(delta, cap)

    def f_and_slope(mu):
        psi, slope = 0.0, 0.0
        for j in range(n):
            if j != low and b[j] != 0.0:
                gap = a[j] * a[j] - d1 - mu
                if gap <= 0.0:  # at or past the pole: right of the root
                    return np.inf, 1.0
                term = b[j] * b[j] / gap
                psi += term
                slope += term / gap
        return mu * (1.0 + psi) - z1, 1.0 + psi + mu * slope

    psi0 = f_and_slope(0.0)[1] - 1.0
    mu = z1 / (1.0 + psi0)  # F(mu) >= 0 here: right of the root, if below the pole
    if not mu < hi:
        mu = 0.5 * hi
    for _ in range(200):
        f, slope = f_and_slope(mu)
        if f == 0.0:
            break
        if f > 0.0:
            hi = mu
        else:
            lo = mu
        step = mu - f / slope
        nxt = step if lo < step < hi else 0.5 * (lo + hi)
        if abs(nxt - mu) <= 1e-16 * mu or hi - lo <= 1e-16 * hi:
            mu = nxt
            break
        mu = nxt
    mu = min(mu, cap)
    return math.sqrt(d1 + mu)


@njit(cache=True)
def _sigma_min_2(a1, a2, b1, b2):
    """:func:`sigma_min_diagonal` for ``n = 2`` in closed form, with high relative accuracy:
    ``lambda_min = det / lambda_max`` of ``M M^T``, where ``det`` is the sum of the squared
    2 x 2 minors of ``M`` (Cauchy-Binet: ``a1^2 b2^2 + a2^2 b1^2 + a1^2 a2^2``, no
    cancellation) and ``lambda_max = (tr + sqrt((m11 - m22)^2 + 4 m12^2)) / 2`` (none either)."""
    m11, m22, m12 = a1 * a1 + b1 * b1, a2 * a2 + b2 * b2, b1 * b2
    top = 0.5 * (m11 + m22 + math.sqrt((m11 - m22) ** 2 + 4.0 * m12 * m12))
    if top == 0.0:
        return 0.0
    det = (a1 * b2) ** 2 + (a2 * b1) ** 2 + (a1 * a2) ** 2
    return math.sqrt(det / top)


@njit(cache=True)
def sigma_min(b):
    """Smallest singular value of the ``(m, k)`` matrix ``b`` (``m >= k``; destroyed), by
    one-sided Jacobi: columns are rotated until orthogonal, their norms are then the singular
    values (accurate to about ``eps`` times the largest, as LAPACK's)."""
    m, k = b.shape
    for _ in range(60):
        rotated = False
        for p in range(k - 1):
            for r in range(p + 1, k):
                alpha, beta, gamma = 0.0, 0.0, 0.0
                for i in range(m):
                    alpha += b[i, p] * b[i, p]
                    beta += b[i, r] * b[i, r]
                    gamma += b[i, p] * b[i, r]
                if gamma == 0.0 or abs(gamma) <= 1e-15 * math.sqrt(alpha * beta):
                    continue
                rotated = True
                zeta = (beta - alpha) / (2.0 * gamma)
                t = (1.0 if zeta >= 0 else -1.0) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                c = 1.0 / math.sqrt(1.0 + t * t)
                s = c * t
                for i in range(m):
                    x, y = b[i, p], b[i, r]
                    b[i, p] = c * x - s * y
                    b[i, r] = s * x + c * y
        if not rotated:
            break
    low = np.inf
    for p in range(k):
        total = 0.0
        for i in range(m):
            total += b[i, p] * b[i, p]
        low = min(low, math.sqrt(total))
    return low


@njit(cache=True)
def determinant(a):
    """``det a`` by Gaussian elimination with partial pivoting (as LAPACK ``getrf``)."""
    a = a.copy()
    m = a.shape[0]
    det = 1.0
    for c in range(m):
        p = c
        for r in range(c + 1, m):
            if abs(a[r, c]) > abs(a[p, c]):
                p = r
        if a[p, c] == 0.0:
            return 0.0
        if p != c:
            for k in range(m):
                a[c, k], a[p, k] = a[p, k], a[c, k]
            det = -det
        det *= a[c, c]
        for r in range(c + 1, m):
            f = a[r, c] / a[c, c]
            for k in range(c, m):
                a[r, k] -= f * a[c, k]
    return det


@njit(cache=True)
def platform(dp_hat, p, p_det):
    """The platform measures of :func:`sccli.core.sc.platform_measures` at ``N`` points from
    ``dp_hat (N, n, dof)``: ``p`` the smallest singular value, ``p_det`` the determinant when
    square; NaN where an entry is not finite (and ``p_det`` NaN unless ``n = dof``)."""
    for k in range(dp_hat.shape[0]):
        p[k], p_det[k] = _platform_of(dp_hat[k])


@njit(cache=True)
def _platform_of(a):
    """``(p, p_det)`` of one row-normalised ``D_p phi`` ``a (n, dof)`` (see :func:`platform`)."""
    n, dof = a.shape
    if not np.isfinite(a).all():
        return np.nan, np.nan
    p = sigma_min(a.copy() if n >= dof else a.T.copy())
    return p, (determinant(a) if n == dof else np.nan)
