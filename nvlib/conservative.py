"""Conservative one-degree-of-freedom systems x'' + f(x) = 0 (lecture 1.3).

The energy integral v^2/2 + F(x) = h with F(x) = int_0^x f (Eqs. 1.3.1-1.3.3) turns the
phase portrait into level curves of energy: minima of the potential are centres, maxima
saddles, and the level through a saddle is the separatrix.  The speed on a level is
v = +/- sqrt(2 (h - F(x))) -- Eq. (1.3.6) of the seed carries a spurious factor 2.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ._validation import check_int, check_array, check_real
from .systems import System

__all__ = ["ConservativeSDOF", "Equilibrium", "duffing_free_frequency", "duffing_free_period",
           "duffing_free_response", "pendulum_period"]


@lru_cache(maxsize=8)
def _gauss_legendre_half_pi(n):
    """Gauss--Legendre nodes and weights on (-pi/2, pi/2) (cached: eigvalsh is slow)."""
    x, w = np.polynomial.legendre.leggauss(n)
    x, w = 0.5 * np.pi * x, 0.5 * np.pi * w
    x.flags.writeable = False
    w.flags.writeable = False
    return x, w


@dataclass(frozen=True)
class Equilibrium:
    """An equilibrium of x'' + f(x) = 0: position, potential value and type.

    ``kind`` is "centre" (potential minimum, also a flat one such as x = 0 of
    x'' + x^3 = 0), "saddle" (maximum, also a flat one) or "cusp" (inflection of the
    potential, f' = 0 and f keeps its sign: degenerate).
    """

    x: float
    potential: float
    kind: str


class ConservativeSDOF(System):
    """The oscillator x'' + f(x) = 0 with states (x, v).

    Parameters
    ----------
    restoring : callable
        f(x) (force per unit mass), vectorised over numpy arrays.
    potential : callable, optional
        F(x) = int_0^x f(s) ds. Computed by quadrature when omitted.
    name : str, optional

    Examples
    --------
    Example 1.3.1 of the seed, x'' + x - 0.1 x^3 = 0:

    >>> osc = ConservativeSDOF.polynomial([0.0, 1.0, 0.0, -0.1])
    >>> [e.kind for e in osc.equilibria((-6, 6))]
    ['saddle', 'centre', 'saddle']
    """

    def __init__(self, restoring, potential=None, name="ConservativeSDOF"):
        if not callable(restoring):
            raise ValueError("`restoring` must be a callable f(x).")
        if potential is not None and not callable(potential):
            raise ValueError("`potential` must be a callable F(x) or None.")

        def rule(t, x, p):
            q, v = x
            return np.array([v, -np.asarray(restoring(q), dtype=float) * np.ones_like(q)])

        super().__init__(rule, ("x", "v"), name=name)
        object.__setattr__(self, "restoring", restoring)
        object.__setattr__(self, "_potential", potential)

    @classmethod
    def polynomial(cls, coefficients, name=None):
        """f(x) = sum_k c_k x^k from coefficients ``[c0, c1, c2, ...]``; F is exact."""
        c = check_array("coefficients", coefficients, ndim=1)
        f = np.polynomial.Polynomial(c)
        F = f.integ()                      # F(0) = 0
        terms = []
        for k, ck in enumerate(c):
            if ck == 0:
                continue
            mono = "" if k == 0 else "x" if k == 1 else f"x^{k}"
            mag = f"{abs(ck):g}" if (abs(ck) != 1 or k == 0) else ""
            terms.append(("- " if ck < 0 else "+ ") + mag + mono)
        body = " ".join(terms).lstrip("+ ") if terms else "0"
        label = name or f"x'' {'' if body.startswith('-') else '+ '}{body} = 0"
        osc = cls(f, F, name=label)
        object.__setattr__(osc, "coefficients", c)
        return osc

    def potential(self, x):
        """Potential energy per unit mass F(x), with F(0) = 0."""
        x = np.asarray(x, dtype=float)
        if self._potential is not None:
            return np.asarray(self._potential(x), dtype=float)
        from scipy.integrate import quad
        vals = [quad(self.restoring, 0.0, xi)[0] for xi in np.atleast_1d(x).ravel()]
        return np.array(vals).reshape(x.shape)

    def energy(self, state):
        """h = v^2/2 + F(x) for states of shape (2, ...)."""
        q, v = np.asarray(state, dtype=float)
        return 0.5 * v**2 + self.potential(q)

    def velocity(self, x, h):
        """Speed v = sqrt(2 (h - F(x))) on energy level ``h`` (NaN where F(x) > h).

        This is Eq. (1.3.6) corrected: the seed's extra leading factor 2 would double the
        speed and break energy conservation.
        """
        h = check_real("h", h)
        with np.errstate(invalid="ignore"):
            return np.sqrt(2 * (h - self.potential(x)))

    def equilibria(self, x_range=(-10.0, 10.0), n_grid=4001):
        """Equilibria (zeros of f) in ``x_range``, classified from F'' = f'.

        Simple zeros are found by sign changes and Brent's method; a double zero (cusp)
        by a minimum of ``abs(f)`` that reaches zero.
        """
        a, b = check_array("x_range", x_range, shape=(2,))
        if not b > a:
            raise ValueError("`x_range` must be increasing (a, b) with b > a.")
        xs = np.linspace(a, b, int(n_grid))
        fs = np.asarray(self.restoring(xs), dtype=float) * np.ones_like(xs)
        roots = []
        for i in np.flatnonzero(fs == 0):
            roots.append(xs[i])
        for i in np.flatnonzero(np.sign(fs[:-1]) * np.sign(fs[1:]) < 0):
            from scipy.optimize import brentq
            roots.append(brentq(self.restoring, xs[i], xs[i + 1], xtol=1e-14))
        # touching zeros: local minima of |f| that are (numerically) zero
        af = np.abs(fs)
        scale = max(1.0, af.max())
        for i in range(1, xs.size - 1):
            if af[i] <= af[i - 1] and af[i] <= af[i + 1] and af[i] < 1e-6 * scale \
                    and np.sign(fs[i - 1]) == np.sign(fs[i + 1]) != 0:
                roots.append(xs[i])
        roots = np.unique(np.round(np.array(roots, dtype=float), 10))
        h = 1e-5 * max(1.0, b - a)
        out = []
        for r in roots:
            slope = (float(self.restoring(r + h)) - float(self.restoring(r - h))) / (2 * h)
            kind = "centre" if slope > 1e-8 else "saddle" if slope < -1e-8 else "cusp"
            if kind == "cusp":      # f' = 0: a flat minimum or maximum if f changes sign
                d = 1e-3 * max(1.0, b - a)
                fl, fr = float(self.restoring(r - d)), float(self.restoring(r + d))
                kind = "centre" if fl < 0 < fr else "saddle" if fl > 0 > fr else "cusp"
            out.append(Equilibrium(x=float(r), potential=float(self.potential(r)), kind=kind))
        return out

    def period(self, x0, x_range=(-10.0, 10.0), n_nodes=128, n_grid=4001):
        r"""Period of the oscillation released from rest at ``x0`` (energy quadrature).

        The orbit through (x0, 0) has energy h = F(x0).  The force pushes it towards the
        centre; it turns again at the first point x1 beyond where F(x1) = h, and

        .. math:: T = 2\int_{x_1}^{x_0}\frac{\mathrm dx}{\sqrt{2\,(h - F(x))}} .

        With x = c + d sin(theta), c = (x0 + x1)/2, d = (x0 - x1)/2 the inverse-square-root
        end singularities disappear and Gauss--Legendre quadrature converges exponentially
        for a smooth potential.  An asymmetric potential (a quadratic term) is handled:
        the period then depends on the side of the centre x0 lies on.

        Parameters
        ----------
        x0 : float or array_like
            Release point(s), the turning point of the orbit (not an equilibrium).
        x_range : (float, float)
            Interval searched for the other turning point; must contain x0.
        n_nodes : int
            Gauss--Legendre nodes in theta.
        n_grid : int
            Points of the (geometrically spaced) search for x1.

        Returns
        -------
        float or ndarray
            Period(s) in s, shaped like ``x0``.

        Raises
        ------
        ValueError
            If x0 lies outside ``x_range`` or at an equilibrium, or if the orbit does not
            turn inside ``x_range`` (it escapes over a saddle) or reaches a saddle
            (separatrix: infinite period).

        Examples
        --------
        >>> osc = ConservativeSDOF.polynomial([0.0, 1.0])          # x'' + x = 0
        >>> bool(abs(osc.period(0.5) - 2 * np.pi) < 1e-9)
        True
        >>> duffing = ConservativeSDOF.polynomial([0.0, 1.0, 0.0, 1.0])   # x'' + x + x^3 = 0
        >>> round(duffing.period(1.0), 6)                         # 4 K(1/4) / sqrt(2)
        4.768022
        """
        lo, hi = check_array("x_range", x_range, shape=(2,))
        if not hi > lo:
            raise ValueError("`x_range` must be increasing (a, b) with b > a.")
        n_nodes = check_int("n_nodes", n_nodes, 2)
        n_grid = check_int("n_grid", n_grid, 10)
        xs0 = check_array("x0", np.atleast_1d(np.asarray(x0, dtype=float)))
        theta, weights = _gauss_legendre_half_pi(n_nodes)
        steps = np.concatenate(([0.0], np.geomspace(1e-9, 1.0, n_grid)))
        out = np.empty(xs0.size)
        for i, xa in enumerate(xs0.ravel()):
            if not lo <= xa <= hi:
                raise ValueError(f"`x0` = {xa:g} lies outside `x_range` = ({lo:g}, {hi:g}).")
            f0 = float(self.restoring(xa))
            if f0 == 0.0:
                raise ValueError(f"`x0` = {xa:g} is an equilibrium (f(x0) = 0): no oscillation.")
            h = float(self.potential(xa))
            end = hi if f0 < 0 else lo                 # the force -f(x0) points this way
            xs = xa + (end - xa) * steps
            gap = self.potential(xs) - h
            up = np.flatnonzero(gap[2:] >= 0.0)
            if up.size == 0:
                raise ValueError(f"the orbit released at `x0` = {xa:g} does not turn inside "
                                 f"`x_range` = ({lo:g}, {hi:g}): it escapes over a saddle.")
            k = up[0] + 2
            from scipy.optimize import brentq
            x1 = brentq(lambda x: float(self.potential(x)) - h, xs[k - 1], xs[k], xtol=1e-15,
                        rtol=4 * np.finfo(float).eps)
            along = np.asarray(self.restoring(xs[:k + 1]), dtype=float)
            scale = max(float(np.max(np.abs(along))), 1e-300)
            if abs(float(self.restoring(x1))) < 1e-7 * scale:
                raise ValueError(f"the orbit released at `x0` = {xa:g} reaches a saddle at "
                                 f"{x1:g} (separatrix): its period is infinite.")
            c, d = 0.5 * (xa + x1), 0.5 * abs(xa - x1)
            depth = h - self.potential(c + d * np.sin(theta))
            if not np.all(depth > 0.0):
                raise ValueError(f"the orbit released at `x0` = {xa:g} is too close to a "
                                 "separatrix for the quadrature (h - F(x) rounds to 0).")
            out[i] = 2.0 * np.sum(weights * d * np.cos(theta) / np.sqrt(2.0 * depth))
        return float(out[0]) if np.ndim(x0) == 0 else out.reshape(np.shape(x0))

    def separatrix_levels(self, x_range=(-10.0, 10.0)):
        """Energy levels through the saddles and cusps (the separatrices)."""
        return sorted({round(e.potential, 12) for e in self.equilibria(x_range)
                       if e.kind in ("saddle", "cusp")})

    def plot_portrait(self, xlim, vlim, levels, ax=None, separatrix=True, **kwargs):
        """Phase portrait from energy levels, separatrices in red, equilibria marked."""
        from .plotting import get_ax, plot_energy_contours, plot_fixed_point
        ax = get_ax(ax)
        eq = self.equilibria(xlim)
        sep = self.separatrix_levels(xlim) if separatrix else None
        plot_energy_contours(self.energy, xlim, vlim, levels, ax=ax, highlight=sep, **kwargs)
        for e in eq:
            plot_fixed_point(e.x, 0.0, e.kind == "centre", ax=ax)
            ax.annotate(e.kind[0].upper(), (e.x, 0.0), textcoords="offset points",
                        xytext=(4, 6))
        return ax


def _duffing_parameter(amplitude, alpha, omega0):
    """Checked, broadcast (a, alpha, omega0) and w2 = omega0^2 + alpha a^2, m = alpha a^2 / (2 w2)."""
    omega0 = check_real("omega0", omega0, 0.0, low_open=True)
    a = check_array("amplitude", amplitude)
    al = check_array("alpha", alpha)
    a, al = np.broadcast_arrays(a, al)
    x = al * a**2
    bad = x <= -omega0**2
    if np.any(bad):
        i = np.flatnonzero(bad.ravel())[0]
        ai, ali = a.ravel()[i], al.ravel()[i]
        limit = omega0 / np.sqrt(-ali)
        raise ValueError(
            f"`amplitude` = {ai:g} is outside the allowed range abs(amplitude) < "
            f"omega0/sqrt(-alpha) = {limit:g} for the softening oscillator (alpha = {ali:g}): "
            "the orbit released from rest there lies on or outside the separatrix.")
    w2 = omega0**2 + x
    return w2, x / (2.0 * w2)


def _scalar_or_array(value, *inputs):
    return float(value) if all(np.ndim(v) == 0 for v in inputs) else value


def duffing_free_frequency(amplitude, alpha, omega0=1.0):
    r"""Exact frequency of the free, undamped Duffing oscillator released from rest.

    For u'' + omega0^2 u + alpha u^3 = 0 with u(0) = a, u'(0) = 0 the energy integral
    gives, with K the complete elliptic integral of the first kind (parameter m),

    .. math:: \omega = \frac{\pi\sqrt{\omega_0^2 + \alpha a^2}}{2K(m)},\qquad
              m = \frac{\alpha a^2}{2(\omega_0^2 + \alpha a^2)} .

    Hardening (alpha > 0, 0 < m < 1/2) and softening (alpha < 0, m < 0) springs are both
    covered; a softening orbit must stay inside the separatrix, abs(a) < omega0/sqrt(-alpha).
    For small x = alpha a^2/omega0^2, omega/omega0 = 1 + 3x/8 - 21x^2/256 + ...

    Parameters
    ----------
    amplitude : float or array_like
        Release displacement a (the amplitude of the oscillation), in the unit of u.
    alpha : float or array_like
        Cubic stiffness per unit mass, in rad^2/s^2 per unit of u squared; broadcast
        against ``amplitude``.
    omega0 : float
        Linear natural frequency in rad/s, > 0.

    Returns
    -------
    float or ndarray
        Frequency in rad/s (a float when both ``amplitude`` and ``alpha`` are scalars).

    Raises
    ------
    ValueError
        If ``omega0`` <= 0, an input is not finite, or (softening) ``amplitude`` is not
        inside the separatrix.

    Examples
    --------
    >>> round(duffing_free_frequency(1.0, 1.0), 6)      # u'' + u + u^3 = 0, a = 1
    1.317776
    >>> round(duffing_free_frequency(0.5, -1.0), 6)     # softening, inside abs(a) < 1
    0.900386
    """
    from scipy.special import ellipk
    w2, m = _duffing_parameter(amplitude, alpha, omega0)
    return _scalar_or_array(np.pi * np.sqrt(w2) / (2.0 * ellipk(m)), amplitude, alpha)


def duffing_free_period(amplitude, alpha, omega0=1.0):
    r"""Exact period of the free, undamped Duffing oscillator released from rest.

    The period of u'' + omega0^2 u + alpha u^3 = 0, u(0) = a, u'(0) = 0 is

    .. math:: T = \frac{4K(m)}{\sqrt{\omega_0^2 + \alpha a^2}},\qquad
              m = \frac{\alpha a^2}{2(\omega_0^2 + \alpha a^2)},

    that is 2 pi / :func:`duffing_free_frequency`.

    Parameters
    ----------
    amplitude : float or array_like
        Release displacement a, in the unit of u.
    alpha : float or array_like
        Cubic stiffness per unit mass (broadcast against ``amplitude``); negative values
        (softening) need abs(amplitude) < omega0/sqrt(-alpha).
    omega0 : float
        Linear natural frequency in rad/s, > 0.

    Returns
    -------
    float or ndarray
        Period in s.

    Raises
    ------
    ValueError
        As :func:`duffing_free_frequency`.

    Examples
    --------
    >>> round(duffing_free_period(1.0, 1.0), 6)         # 4 K(1/4) / sqrt(2)
    4.768022
    """
    from scipy.special import ellipk
    w2, m = _duffing_parameter(amplitude, alpha, omega0)
    return _scalar_or_array(4.0 * ellipk(m) / np.sqrt(w2), amplitude, alpha)


def pendulum_period(theta0, omega0=1.0):
    r"""Exact period of the free, undamped pendulum released from rest at angle theta0.

    For theta'' + omega0^2 sin(theta) = 0, theta(0) = theta0, theta'(0) = 0,

    .. math:: T = \frac{4}{\omega_0}K\!\left(\sin^2\frac{\theta_0}{2}\right),

    with K the complete elliptic integral of the first kind of parameter m = k^2
    (``scipy.special.ellipk``).  For small theta0, T omega0/(2 pi) =
    1 + theta0^2/16 + 11 theta0^4/3072 + ...

    Parameters
    ----------
    theta0 : float or array_like
        Release angle in rad, 0 <= abs(theta0) < pi (at pi the pendulum sits on the
        inverted equilibrium, on the separatrix).
    omega0 : float
        Small-amplitude frequency sqrt(g/l) in rad/s, > 0.

    Returns
    -------
    float or ndarray
        Period in s, shaped like ``theta0``.

    Raises
    ------
    ValueError
        If ``omega0`` <= 0 or some abs(theta0) >= pi.

    Examples
    --------
    >>> round(pendulum_period(np.pi / 2) / (2 * np.pi), 6)    # 90 degrees, omega0 = 1
    1.180341
    """
    from scipy.special import ellipk
    omega0 = check_real("omega0", omega0, 0.0, low_open=True)
    th = check_array("theta0", theta0)
    if np.any(np.abs(th) >= np.pi):
        bad = th.ravel()[np.flatnonzero(np.abs(th.ravel()) >= np.pi)[0]]
        raise ValueError(f"`theta0` = {bad:g} is outside the allowed range "
                         "0 <= abs(theta0) < pi (rad): the orbit would reach the separatrix.")
    return _scalar_or_array(4.0 * ellipk(np.sin(th / 2.0) ** 2) / omega0, theta0)


def duffing_free_response(t, amplitude, alpha, omega0=1.0):
    r"""Exact free response of the undamped Duffing oscillator released from rest.

    For u'' + omega0^2 u + alpha u^3 = 0 with u(0) = a, u'(0) = 0 the solution is a Jacobi
    elliptic cosine,

    .. math:: u(t) = a\,\mathrm{cn}(W t \mid m),\qquad W = \sqrt{\omega_0^2 + \alpha a^2},
              \qquad m = \frac{\alpha a^2}{2W^2},

    with period 4K(m)/W (:func:`duffing_free_period`).  A softening spring (alpha < 0) has
    m < 0, evaluated through cn(x | m) = cd(x sqrt(1 - m) | -m/(1 - m)) so that the
    parameter passed to ``scipy.special.ellipj`` lies in [0, 1).

    Parameters
    ----------
    t : float or array_like
        Times in s.
    amplitude : float
        Release displacement a, in the unit of u.
    alpha : float
        Cubic stiffness per unit mass, in rad^2/s^2 per unit of u squared; a negative value
        (softening) needs abs(amplitude) < omega0/sqrt(-alpha).
    omega0 : float
        Linear natural frequency in rad/s, > 0.

    Returns
    -------
    float or ndarray
        u(t), shaped like ``t``.

    Raises
    ------
    ValueError
        As :func:`duffing_free_frequency` (bad ``omega0``, or a softening orbit outside the
        separatrix).

    Examples
    --------
    >>> T = duffing_free_period(1.0, 1.0)
    >>> round(float(duffing_free_response(T / 2, 1.0, 1.0)), 12)     # half a period: u = -a
    -1.0
    """
    from scipy.special import ellipj
    w2, m = _duffing_parameter(float(amplitude), float(alpha), omega0)
    a = float(amplitude)
    tt = check_array("t", t)
    x = np.sqrt(w2) * tt
    if m >= 0.0:
        u = a * ellipj(x, m)[1]
    else:
        sn, cn, dn, _ = ellipj(x * np.sqrt(1.0 - m), -m / (1.0 - m))
        u = a * cn / dn
    return float(u) if np.ndim(t) == 0 else u
