r"""The set of endpoints a bounded swing control can reach (scalar numba kernels).

With time to go ``sigma`` and ``b(sigma) = (sin sigma, cos sigma)``, the endpoints
``int_0^Theta b u dsigma`` of the controls ``|u| <= u_max`` form a convex set, symmetric about
the origin, whose boundary points are the bang-bang endpoints ``u_max E(phi)``,
``E(phi) = int_0^Theta b sign(cos(sigma - phi)) dsigma`` (the support point of the outer
normal ``(sin phi, cos phi)``). :func:`minimum_bound` gives the smallest ``u_max`` that
reaches a given ``d``: the root in ``phi`` of the angle between ``d`` and ``E(phi)``.

Modes (rows of the endpoint condition): :data:`BOTH` (position and velocity), :data:`SIN`
(position only: free touchdown velocity), :data:`COS` (velocity only).
"""

from __future__ import annotations

import math

from ..model.compiled import njit
from .kernels import gramian, x_minus_sin

__all__ = [
    "BOTH",
    "COS",
    "SIN",
    "arc_sign",
    "bang_endpoint",
    "linear_moments",
    "minimum_bound",
    "moments",
    "square_moments",
    "switch_point",
    "switch_range",
]

_HALF_PI = 0.5 * math.pi
BOTH, SIN, COS = 0, 1, 2


@njit
def moments(a, b):
    """Integrals over ``[a, b]`` of ``sin^2, sin cos, cos^2, sin, cos`` (stable)."""
    ss, sc, cc = square_moments(a, b)
    i_s, i_c = linear_moments(a, b)
    return ss, sc, cc, i_s, i_c


@njit
def square_moments(a, b):
    """Integrals over ``[a, b]`` of ``sin^2, sin cos, cos^2`` (series for short pieces)."""
    length, half = b - a, 0.5 * (a + b)
    xs, sl = x_minus_sin(length), math.sin(length)
    sh, ch = math.sin(half), math.cos(half)
    return 0.5 * xs + sl * sh * sh, sl * sh * ch, 0.5 * xs + sl * ch * ch


@njit
def linear_moments(a, b):
    """Integrals over ``[a, b]`` of ``sin`` and ``cos`` (half-angle form: no cancellation)."""
    half = 0.5 * (a + b)
    h2 = 2.0 * math.sin(0.5 * (b - a))
    return math.sin(half) * h2, math.cos(half) * h2


@njit
def switch_range(phi, big):
    """Indices ``k0 .. k1`` of the zeros of ``cos(sigma - phi)`` bounding pieces of ``[0, Theta]``.

    The zeros are :func:`switch_point` ``(k, phi)``; the range has one spare zero each side.
    """
    k0 = int(math.floor((-phi - _HALF_PI) / math.pi)) - 1
    k1 = int(math.ceil((big - phi - _HALF_PI) / math.pi)) + 1
    return k0, k1


@njit
def switch_point(k, phi):
    """Zero ``k`` of ``cos(sigma - phi)`` in time to go: ``phi + pi/2 + k pi`` [-]."""
    return phi + _HALF_PI + k * math.pi


@njit
def arc_sign(k):
    """Sign of ``cos(sigma - phi)`` on the half period after zero ``k`` (+1 for odd ``k``)."""
    return 1.0 if (k + 1) % 2 == 0 else -1.0


@njit
def bang_endpoint(phi, big):
    """Bang-bang endpoint ``E(phi) = int b sign(cos(sigma - phi))`` and ``dE/dphi``."""
    e1 = e2 = f1 = f2 = 0.0
    k0, k1 = switch_range(phi, big)
    for k in range(k0, k1 + 1):
        z = switch_point(k, phi)
        a, b = max(z, 0.0), min(z + math.pi, big)
        if b > a:
            i_s, i_c = linear_moments(a, b)
            sg = arc_sign(k)
            e1 += sg * i_s
            e2 += sg * i_c
        if 0.0 < z < big:
            sg = 2.0 if k % 2 == 0 else -2.0
            f1 += sg * math.sin(z)
            f2 += sg * math.cos(z)
    return e1, e2, f1, f2


@njit
def abs_sin_integral(x):
    """``int_0^x |sin s| ds`` for ``x >= 0`` (stable for small ``x``)."""
    n = math.floor(x / math.pi)
    r = x - n * math.pi
    h = math.sin(0.5 * r)
    return 2.0 * n + 2.0 * h * h


@njit
def _whitened(big):
    """Cholesky factor ``(L11, L21, L22)`` of the Gramian, ``W = L L^T``."""
    w11, w12, _, det = gramian(big)
    l11 = math.sqrt(w11)
    return l11, w12 / l11, math.sqrt(det / w11)


@njit
def _angle_residual(t, big, l11, l21, l22, dh1, dh2):
    """Angle from whitened ``d`` to the whitened bang-bang endpoint of normal angle ``t``."""
    c2 = math.cos(t) / l22
    c1 = (math.sin(t) - l21 * c2) / l11
    phi = math.atan2(c1, c2)
    e1, e2, f1, f2 = bang_endpoint(phi, big)
    eh1 = e1 / l11
    eh2 = (e2 - l21 * eh1) / l22
    r = math.atan2(eh1 * dh2 - eh2 * dh1, eh1 * dh1 + eh2 * dh2)
    # derivative: d angle(e_hat)/dt = (e_hat x e_hat') / |e_hat|^2 with e_hat' = L^-1 E' dphi/dt
    dc2 = -math.sin(t) / l22
    dc1 = (math.cos(t) - l21 * dc2) / l11
    dphi = (c2 * dc1 - c1 * dc2) / (c1 * c1 + c2 * c2)
    fh1 = f1 / l11 * dphi
    fh2 = (f2 * dphi - l21 * fh1) / l22
    slope = (eh2 * fh1 - eh1 * fh2) / (eh1 * eh1 + eh2 * eh2)
    return r, slope, phi, eh1, eh2


@njit
def minimum_bound(big, d1, d2, mode, phi0=math.nan):
    """Smallest ``u_max`` that reaches ``d`` in ``Theta = big``, and the bang-bang phase.

    Returns ``(u_min, phi)``: at ``u_max = u_min`` only ``u_min sign(cos(sigma - phi))``
    reaches ``d``. ``mode`` as in :func:`bounded_solve`; ``phi0`` a starting phase (that of a
    neighbouring problem; NaN: start from the direction of ``d``).
    """
    if mode == SIN:
        return abs(d1) / abs_sin_integral(big), _HALF_PI if d1 >= 0.0 else -_HALF_PI
    if mode == COS:
        total = abs_sin_integral(big + _HALF_PI) - 1.0
        return abs(d2) / total, 0.0 if d2 >= 0.0 else math.pi
    l11, l21, l22 = _whitened(big)
    dh1 = d1 / l11
    dh2 = (d2 - l21 * dh1) / l22
    if math.isnan(phi0):
        t = math.atan2(dh1, dh2)
    else:  # the whitened normal of phase phi0: L^T (sin phi0, cos phi0)
        c1, c2 = math.sin(phi0), math.cos(phi0)
        t = math.atan2(l11 * c1 + l21 * c2, l22 * c2)
    r, slope, phi, eh1, eh2 = _angle_residual(t, big, l11, l21, l22, dh1, dh2)
    # bracket [ta, tb] with r(ta) < 0 < r(tb); r increases with t (convex set traversal)
    ta, tb = t, t
    ra, rb = r, r
    newton = abs(r / slope) if slope > 0.0 else abs(r)
    step = min(max(1.5 * newton, 1e-9), 0.5)
    for _ in range(60):
        if ra <= 0.0 <= rb:
            break
        if ra > 0.0:
            ta -= step
            ra = _angle_residual(ta, big, l11, l21, l22, dh1, dh2)[0]
        else:
            tb += step
            rb = _angle_residual(tb, big, l11, l21, l22, dh1, dh2)[0]
        step = min(2.0 * step, 0.5)
    for _ in range(100):
        if r == 0.0 or tb - ta <= 4e-16 * max(1.0, abs(t)):
            break
        nt = t - r / slope if slope > 0.0 else 0.5 * (ta + tb)
        if not ta < nt < tb:
            nt = 0.5 * (ta + tb)
        small = abs(nt - t) <= 1e-13 * max(1.0, abs(t))  # quadratic convergence: last step
        t = nt
        r, slope, phi, eh1, eh2 = _angle_residual(t, big, l11, l21, l22, dh1, dh2)
        if r < 0.0:
            ta = t
        else:
            tb = t
        if small or abs(r) <= 1e-16:
            break
    return (eh1 * dh1 + eh2 * dh2) / (eh1 * eh1 + eh2 * eh2), phi
