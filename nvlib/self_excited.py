r"""Self-excited oscillators (lecture 34 · 6.4): closed forms of negative damping.

One module for the closed forms of lecture 34, beside the models (``VanDerPol``,
``Rayleigh``, ``FroudePendulum`` in :mod:`nvlib.models`) and the numerics that check them
(:func:`nvlib.shoot`, :func:`nvlib.measure_oscillation`): the relaxation period of the van
der Pol oscillator for large eps, and the limit-cycle amplitude of a pendulum with
negative linear and positive quadratic damping by averaging and by the energy balance on
the exact pendulum orbit.  (Identification of damping from decay records, lecture 33, is
:mod:`nvlib.identification`.)
"""
from __future__ import annotations

import math

import numpy as np

from ._validation import check_array, check_int, check_real

__all__ = ["AIRY_ALPHA", "relaxation_period", "froude_amplitude"]


def _airy_alpha():
    from scipy.special import ai_zeros
    return float(-ai_zeros(1)[0][0])


#: alpha = 2.338107..., minus the first zero of the Airy function Ai (Ai(-alpha) = 0).
AIRY_ALPHA = 2.338107410459767


def relaxation_period(eps, terms=2):
    r"""Asymptotic period of the van der Pol relaxation oscillation for large eps.

    For x'' - eps (1 - x^2) x' + x = 0 (Dorodnitsyn 1947; Bender & Orszag 1978, sec. 11.4)

    .. math:: T = (3 - 2\ln 2)\,\varepsilon + 3\alpha\,\varepsilon^{-1/3}
              - \tfrac23\,\frac{\ln\varepsilon}{\varepsilon} + O(\varepsilon^{-1}),

    alpha = 2.338107 the first zero of Ai(-x).  The first term is the time spent on the
    slow branches of the cubic; the second the delay at the fold, where the motion leaves
    the slow manifold on the Airy time scale eps^(-1/3).

    Parameters
    ----------
    eps : float or array_like
        eps > 0 (the expansion is meaningful for eps >~ 5).
    terms : int
        1, 2 or 3 terms of the expansion.

    Returns
    -------
    float or ndarray
        The period in units of the time of the equation.

    Examples
    --------
    >>> round(relaxation_period(20.0), 6)
    34.858211
    """
    terms = check_int("terms", terms, 1, 3)
    e = check_array("eps", eps, finite=False)
    if e.size == 0 or not np.all(np.isfinite(e)) or np.any(e <= 0):
        raise ValueError(f"`eps` must be finite and > 0, got {eps!r}.")
    T = (3.0 - 2.0 * math.log(2.0)) * e
    if terms >= 2:
        T = T + 3.0 * AIRY_ALPHA * e ** (-1.0 / 3.0)
    if terms >= 3:
        T = T - (2.0 / 3.0) * np.log(e) / e
    return float(T) if np.ndim(eps) == 0 else T


def froude_amplitude(gamma, omega0=1.0, method="energy"):
    r"""Limit-cycle amplitude of the pendulum with negative linear, positive quadratic damping.

    For theta'' - eps (1 - gamma abs(theta')) theta' + omega0^2 sin(theta) = 0 (small eps;
    :class:`~nvlib.models.FroudePendulum`) the cycle is where the work of the damping over
    one cycle of the conservative motion vanishes,
    :math:`\oint(\dot\theta^2 - \gamma|\dot\theta|^3)\,dt = 0`.

    * ``method="averaging"``: on the linear orbit theta = a cos(omega0 t) (first-order
      averaging): pi a^2 omega0 = (8/3) gamma a^3 omega0^2, so a = 3 pi / (8 gamma omega0).
    * ``method="energy"``: on the exact pendulum orbit of amplitude a, with k = sin(a/2),
      :math:`\oint\dot\theta^2dt = 16\omega_0[E(k) - (1-k^2)K(k)]` and
      :math:`\oint|\dot\theta|^3dt = 8\omega_0^2(\sin a - a\cos a)`; the root of
      2 [E - (1 - k^2) K] = gamma omega0 (sin a - a cos a) in (0, pi) where the net work
      turns from input to loss (the stable cycle).  A cycle exists for gamma omega0 above
      about 2/pi (the balance on the separatrix, a = pi); its amplitude then tends to
      2.82 rad, not pi.

    Parameters
    ----------
    gamma : float
        Quadratic damping relative to the negative linear one, > 0 (s/rad).
    omega0 : float
        Small-amplitude frequency, > 0 (rad/s).
    method : {"energy", "averaging"}

    Returns
    -------
    float
        The amplitude in rad.  ``method="energy"`` raises ``ValueError`` when the balance
        has no root below pi (gamma omega0 too small: the pendulum would go over the top).

    Examples
    --------
    >>> round(froude_amplitude(2.0, method="averaging"), 6)
    0.589049
    >>> round(froude_amplitude(2.0), 6)
    0.599319
    """
    gamma = check_real("gamma", gamma, 0.0, low_open=True)
    omega0 = check_real("omega0", omega0, 0.0, low_open=True)
    if method not in ("energy", "averaging"):
        raise ValueError(f"`method` must be 'energy' or 'averaging', got {method!r}.")
    a_lin = 3.0 * math.pi / (8.0 * gamma * omega0)
    if method == "averaging":
        return a_lin
    from scipy.optimize import brentq
    from scipy.special import ellipe, ellipk

    def balance(a):
        m = math.sin(0.5 * a) ** 2                    # scipy's parameter m = k^2
        return 2.0 * (ellipe(m) - (1.0 - m) * ellipk(m)) - gamma * omega0 * (math.sin(a) - a * math.cos(a))

    # the stable cycle: the first amplitude where the net work changes from input (f > 0)
    # to loss (f < 0); scanned on a grid, since near gamma omega0 = 2/pi a second, unstable
    # cycle appears between it and the separatrix
    grid = np.linspace(1e-2 * min(a_lin, 1.0), math.pi - 1e-6, 400)
    f = np.array([balance(a) for a in grid])
    down = np.flatnonzero((f[:-1] > 0) & (f[1:] <= 0))
    if down.size == 0:
        raise ValueError(f"`gamma` * `omega0` = {gamma * omega0:g} is too small: the energy "
                         "balance has no cycle below pi (about gamma omega0 < 2/pi: the "
                         "pendulum goes over the top); use a larger gamma.")
    lo, hi = grid[down[0]], grid[down[0] + 1]
    return float(brentq(balance, lo, hi, xtol=1e-14))
