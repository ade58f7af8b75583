r"""Melnikov's method for a forced, damped one-degree-of-freedom oscillator (lecture 41).

For an oscillator with a potential V(x) perturbed by weak damping and forcing,

.. math:: \ddot x + V'(x) = -\delta\,\dot x + \gamma\cos\omega t ,

the unperturbed (δ = γ = 0) system may have a saddle x_s (a maximum of V) whose stable and
unstable manifolds coincide in a homoclinic loop q0(t) = (x0(t), v0(t)).  Under the
perturbation the saddle becomes a saddle periodic orbit (a saddle fixed point of the
stroboscopic map) and its manifolds split; their distance at the point q0(-t0) of the loop
is, to first order in (δ, γ), proportional to the **Melnikov function**

.. math:: M(t_0) = \int_{-\infty}^{\infty} v_0(t)\,\bigl[-\delta\,v_0(t)
          + \gamma\cos\omega(t + t_0)\bigr]\,dt = -\delta I + \gamma\,S(\omega)\sin\omega t_0 ,

    I = \int v_0^2\,dt, \qquad S(\omega) = -\int v_0(t)\sin\omega t\,dt

(t = 0 at the loop's turning point, where v0 = 0: the loop is symmetric, x0 even and v0
odd in t, so the cosine integral vanishes).  M has simple zeros -- the manifolds cross
transversally, a homoclinic tangle and chaos (Smale horseshoes) -- when

.. math:: \gamma > \gamma_c = \frac{\delta\,I}{|S(\omega)|} .

:func:`melnikov` finds the saddle, the turning point and the homoclinic orbit of any such
oscillator numerically (from its potential) and evaluates I and S by quadrature;
:func:`two_well_melnikov_threshold` is the closed form of the two-well Duffing oscillator
x'' + δx' + αx + βx³ = γ cos ωt (α < 0 < β), whose loop is x0 = √(2a/β) sech(√a t), a = -α:

.. math:: \gamma_c = \frac{4\,\delta\,a^{3/2}}{3\sqrt{2\beta}\,\pi\,\omega}
          \cosh\frac{\pi\omega}{2\sqrt a}
          \quad\bigl(= \tfrac{4\delta}{3\sqrt2\,\pi\omega}\cosh\tfrac{\pi\omega}{2}
          \text{ for } a = \beta = 1\bigr).

References: Guckenheimer & Holmes (1983), *Nonlinear Oscillations, Dynamical Systems and
Bifurcations of Vector Fields*, sec. 4.5; Moon (1992), *Chaotic and Fractal Dynamics*, ch. 6.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._validation import check_array, check_int, check_real, check_samples, check_steps_per_period
from .results import Result

__all__ = ["melnikov", "Melnikov", "two_well_melnikov_threshold", "two_well_homoclinic_orbit",
           "manifold_splitting", "ManifoldSplitting", "homoclinic_tangency", "HomoclinicTangency"]


# ---------------------------------------------------------------------------------------
# Closed forms of the two-well Duffing oscillator
# ---------------------------------------------------------------------------------------
def _two_well_coefficients(alpha, beta):
    alpha = check_real("alpha", alpha, high=0.0, high_open=True)
    beta = check_real("beta", beta, 0.0, low_open=True)
    return -alpha, beta


def two_well_homoclinic_orbit(t, alpha=-1.0, beta=1.0, side=1):
    """Homoclinic loop of x'' + αx + βx³ = 0 (α < 0 < β) through its turning point at t = 0.

    x0(t) = ± √(2a/β) sech(√a t), v0 = x0' (a = -α); ``side`` +1 the right loop, -1 the left.
    Returns an array (2, len(t)).

    Examples
    --------
    >>> two_well_homoclinic_orbit([0.0], -1.0, 1.0)[:, 0].round(6).tolist()
    [1.414214, -0.0]
    """
    a, beta = _two_well_coefficients(alpha, beta)
    if side not in (1, -1):
        raise ValueError(f"`side` must be +1 (right loop) or -1 (left loop), got {side!r}.")
    t = check_array("t", t, ndim=(0, 1)) * math.sqrt(a)
    amp = side * math.sqrt(2 * a / beta)
    sech = 1.0 / np.cosh(t)
    return np.array([amp * sech, -amp * math.sqrt(a) * sech * np.tanh(t)])


def two_well_melnikov_threshold(delta, omega, alpha=-1.0, beta=1.0):
    r"""Melnikov threshold γc of the two-well Duffing oscillator (closed form).

    For x'' + δx' + αx + βx³ = γ cos ωt with α < 0 < β (a = -α),

    .. math:: \gamma_c = \frac{4\,\delta\,a^{3/2}}{3\sqrt{2\beta}\,\pi\,\omega}
              \cosh\frac{\pi\omega}{2\sqrt a},

    i.e. (4δ / (3√2 π ω)) cosh(πω/2) for the Moon-Holmes form x'' + δx' - x + x³ = γ cos ωt:
    above it the stable and unstable manifolds of the saddle cross (to first order in δ).

    Parameters
    ----------
    delta : float or array_like
        Damping coefficient (>= 0), 1/s.
    omega : float or array_like
        Forcing frequency (> 0), rad/s.
    alpha, beta : float
        Linear (< 0) and cubic (> 0) stiffness per unit mass.

    Returns
    -------
    float or ndarray
        γc, force per unit mass, broadcast over ``delta`` and ``omega``.

    Examples
    --------
    >>> round(two_well_melnikov_threshold(0.15, 1.0), 6)
    0.112953
    """
    a, beta = _two_well_coefficients(alpha, beta)
    d = check_array("delta", delta, ndim=(0, 1))
    w = check_array("omega", omega, ndim=(0, 1))
    if np.any(d < 0):
        raise ValueError(f"`delta` must be >= 0 (a damping coefficient), got {delta!r}.")
    if np.any(w <= 0):
        raise ValueError(f"`omega` must be > 0 (a forcing frequency in rad/s), got {omega!r}.")
    g = (4 * d * a**1.5 / (3 * math.sqrt(2 * beta) * math.pi * w)
         * np.cosh(math.pi * w / (2 * math.sqrt(a))))
    return float(g) if g.ndim == 0 else g


# ---------------------------------------------------------------------------------------
# The general computation
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class Melnikov(Result):
    """Result of :func:`melnikov`: the homoclinic loop and the Melnikov function.

    Attributes
    ----------
    saddle : float
        Position x_s of the saddle (maximum of the potential).
    turning_point : float
        The other end x_t of the loop, V(x_t) = V(x_s), where v = 0 (time t = 0).
    saddle_rate : float
        λ = √(-V''(x_s)), the unstable eigenvalue of the saddle, 1/s.
    t : ndarray, shape (n,)
        Times of the samples of the loop, symmetric about 0.
    x : ndarray, shape (2, n)
        The loop (x0, v0) at ``t`` (v0 < 0 for t > 0 on a right-hand loop).
    damping_integral : float
        I = ∫ v0² dt over the whole loop (the energy the damping removes per unit δ).
    delta, gamma, omega : float
        The perturbation evaluated by :meth:`function` and :attr:`threshold`.
    side : int
        +1 the loop lies at x > x_s, -1 at x < x_s.
    """

    saddle: float
    turning_point: float
    saddle_rate: float
    t: np.ndarray
    x: np.ndarray
    damping_integral: float
    delta: float
    gamma: float
    omega: float
    side: int
    _tail: tuple = (0.0, 0.0)

    def forcing_integral(self, omega=None):
        """S(ω) = -∫ v0(t) sin ωt dt over the whole loop (array over ``omega``)."""
        from scipy.integrate import simpson
        w = np.asarray(self.omega if omega is None else omega, dtype=float)
        if np.any(w <= 0) or not np.all(np.isfinite(w)):
            raise ValueError(f"`omega` must be > 0 and finite, got {omega!r}.")
        half = self.t >= 0
        t, v = self.t[half], self.x[1, half]
        ww = np.atleast_1d(w)[:, None]
        body = simpson(v * np.sin(ww * t), x=t, axis=1)
        # beyond the last sample the loop decays like exp(-lam (t - T)) into the saddle
        T, vT = self._tail
        tail = vT * np.imag(np.exp(1j * ww[:, 0] * T) / (self.saddle_rate - 1j * ww[:, 0]))
        S = -2.0 * (body + tail)
        return float(S[0]) if w.ndim == 0 else S

    def function(self, t0, gamma=None, delta=None):
        """M(t0) = -δ I + γ S(ω) sin ωt0 (array over ``t0``)."""
        g = self.gamma if gamma is None else gamma
        d = self.delta if delta is None else delta
        t0 = np.asarray(t0, dtype=float)
        return -d * self.damping_integral + g * self.forcing_integral() * np.sin(self.omega * t0)

    @property
    def threshold(self):
        """γc = δ I / abs(S(ω)) at the result's δ and ω."""
        return self.threshold_at(self.omega)

    def threshold_at(self, omega, delta=None):
        """γc(ω) = δ I / abs(S(ω)) for other frequencies (and dampings), broadcast."""
        d = self.delta if delta is None else np.asarray(delta, dtype=float)
        g = d * self.damping_integral / np.abs(self.forcing_integral(omega))
        return float(g) if np.ndim(g) == 0 else g

    def section_saddle(self, gamma=None, delta=None, omega=None):
        """First-order point (x, v) of the perturbed saddle orbit on the section t = 0.

        The linearised equation at the saddle, x'' + δ x' - λ² (x - x_s) = γ cos ωt, has
        the periodic solution x_s + Re(A e^{iωt}), A = γ / (-ω² - λ² + iδω): a starting
        guess for :func:`nvlib.saddle_manifolds`.
        """
        g = self.gamma if gamma is None else gamma
        d = self.delta if delta is None else delta
        w = self.omega if omega is None else omega
        return np.array(_saddle_guess(self, d, g, w))

    @property
    def transverse(self):
        """True when γ > γc: M(t0) has simple zeros (transverse homoclinic points)."""
        return bool(self.gamma > self.threshold)

    def __repr__(self):
        return (f"Melnikov(saddle x={self.saddle:.4g}, loop to x={self.turning_point:.4g}, "
                f"I={self.damping_integral:.6g}, S={self.forcing_integral():.6g}, "
                f"gamma_c={self.threshold:.6g})")

    def plot(self, ax=None, n_points=400):
        """M(t0) over one forcing period with its zero line; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        t0 = np.linspace(0, 2 * np.pi / self.omega, n_points)
        lines = ax.plot(t0, self.function(t0), label=f"M(t0), γ = {self.gamma:g}")
        ax.axhline(0, color="0.5", lw=0.8)
        ax.set_xlabel("t0")
        ax.set_ylabel("M(t0)")
        return lines


def _unperturbed(system, delta, gamma):
    """Acceleration a(x) of the undamped, unforced oscillator and the potential V(x)."""
    from .systems import System
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System with states (x, v), got "
                         f"{type(system).__name__}.")
    if system.n_states != 2:
        raise ValueError(f"`system` must have two states (x, v), got {system.n_states} "
                         f"({', '.join(system.states)}).")
    zero = {k: 0.0 for k in (delta, gamma) if k in system.p._fields}
    free = system.with_params(**zero) if zero else system

    def accel(x):
        x = np.asarray(x, dtype=float)
        return np.asarray(free.rule(0.0, (x, np.zeros_like(x)), free.p)[1], dtype=float) \
            * np.ones_like(x)

    pot = getattr(free, "potential", None)
    if callable(pot):
        def potential(x):
            return np.asarray(pot(x), dtype=float)
    else:
        nodes, weights = np.polynomial.legendre.leggauss(64)

        def potential(x):          # V(x) = -int_0^x a(s) ds by 64-point Gauss-Legendre
            x = np.asarray(x, dtype=float)
            s = 0.5 * x[..., None] * (1.0 + nodes)
            return -0.5 * x * (accel(s) * weights).sum(axis=-1)
    return free, accel, potential


def _perturbation_value(system, name, value, what):
    if value is not None:
        return value
    if name in system.p._fields:
        return float(getattr(system.p, name))
    raise ValueError(f"`{what}` must be given: {system.name} has no parameter {name!r}.")


def melnikov(system, *, delta=None, gamma=None, omega=None, side=None, x_range=(-10.0, 10.0),
             n_grid=4001, n_points=8001, rtol=1e-12):
    r"""Melnikov function and threshold of a forced, damped oscillator, from its saddle.

    The oscillator is ẍ + V'(x) = -δ ẋ + γ cos ωt: the conservative part is ``system``
    with its damping and forcing parameters set to zero.  The saddle x_s is the maximum of
    V in ``x_range``; the homoclinic loop is found numerically: the turning point x_t is the
    root of V(x) = V(x_s) beyond the well next to the saddle, and the loop is integrated
    from (x_t, 0) into the saddle (DOP853, ``rtol``).  I = ∫ v0² dt and
    S(ω) = -∫ v0 sin ωt dt follow by Simpson's rule, the exponential tail into the saddle in
    closed form; M(t0) = -δ I + γ S sin ωt0 and γc = δ I / abs(S).

    Parameters
    ----------
    system : System
        A 1-DOF oscillator with states (x, v) whose rule is v' = -V'(x) - δ v + γ cos ωt
        (e.g. ``nv.Duffing(alpha=-1, beta=1, ...)``); its ``potential`` method is used
        when it has one, otherwise V is integrated from the rule.
    delta, gamma, omega : float, optional
        Damping coefficient (1/s), forcing amplitude (force per unit mass) and frequency
        (rad/s); default the system's parameters ``delta``, ``gamma``, ``omega``.
    side : {+1, -1}, optional
        Loop at x > x_s (+1) or x < x_s (-1); default the first side that has one.
    x_range : (float, float)
        Where to look for the saddle and the turning point.
    n_grid : int
        Grid points of the search for the potential's maxima (>= 11).
    n_points : int
        Samples of the half loop (>= 101, odd for Simpson's rule).
    rtol : float
        Relative tolerance of the integration of the loop.

    Returns
    -------
    Melnikov

    Raises
    ------
    ValueError
        When the system has no homoclinic orbit: no saddle (maximum of V) in ``x_range``,
        or the saddle's energy level runs out of ``x_range`` or ends at another saddle (a
        heteroclinic orbit, e.g. the softening Duffing oscillator or the pendulum).

    Examples
    --------
    >>> import nvlib as nv
    >>> m = melnikov(nv.Duffing(delta=0.15, alpha=-1.0, beta=1.0, gamma=0.3, omega=1.0))
    >>> round(m.damping_integral, 8), round(m.threshold, 6)     # I = 4/3 exactly
    (1.33333333, 0.112953)
    """
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq
    from .systems import System
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System with states (x, v), got "
                         f"{type(system).__name__}.")
    delta = check_real("delta", _perturbation_value(system, "delta", delta, "delta"), 0.0)
    gamma = check_real("gamma", _perturbation_value(system, "gamma", gamma, "gamma"))
    omega = check_real("omega", _perturbation_value(system, "omega", omega, "omega"), 0.0,
                       low_open=True)
    lo, hi = check_array("x_range", x_range, shape=(2,))
    if not hi > lo:
        raise ValueError(f"`x_range` must be increasing (a, b) with b > a, got {tuple(x_range)}.")
    n_grid = check_samples(n_grid, "n_grid", 11)
    n_points = check_samples(n_points, "n_points", 101)
    n_points += 1 - n_points % 2
    rtol = check_real("rtol", rtol, 1e-14, 1e-3)
    if side not in (None, 1, -1):
        raise ValueError(f"`side` must be +1, -1 or None, got {side!r}.")
    free, accel, potential = _unperturbed(system, "delta", "gamma")
    label = _describe(system)

    # saddles: sign changes of a = -V' from - to + (V' from + to -: a maximum of V)
    xs_grid = np.linspace(lo, hi, n_grid)
    a_grid = accel(xs_grid)
    saddles = []
    for k in range(n_grid - 1):
        if a_grid[k] < 0 <= a_grid[k + 1]:
            saddles.append(brentq(accel, xs_grid[k], xs_grid[k + 1], xtol=1e-15, rtol=1e-15)
                           if a_grid[k + 1] != 0 else float(xs_grid[k + 1]))
    saddles = sorted(set(saddles))
    if not saddles:
        raise ValueError(f"`system` ({label}) has no homoclinic orbit: its potential has no "
                         f"maximum (saddle) in x_range = ({lo:g}, {hi:g}).")
    h = 1e-5 * max(1.0, hi - lo)
    reasons = []
    for xs in saddles:
        Vs = float(potential(xs))
        hd = 1e-6 * max(1.0, abs(xs))
        lam2 = float(accel(xs + hd) - accel(xs - hd)) / (2 * hd)      # -V''(x_s) > 0
        for sd in ((1, -1) if side is None else (side,)):
            end = hi if sd > 0 else lo
            grid = np.linspace(xs, end, n_grid)[1:]
            dv = potential(grid) - Vs
            above = np.flatnonzero(dv >= 0)
            if not above.size:
                ahead = [x2 for x2 in saddles if (x2 - xs) * sd > 0]
                if ahead:
                    x2 = min(ahead, key=lambda z: abs(z - xs))
                    if abs(float(potential(x2)) - Vs) <= 1e-9 * max(1.0, abs(Vs)):
                        reasons.append(f"the level of the saddle x = {xs:.4g} ends at another "
                                       f"saddle x = {x2:.4g} (a heteroclinic orbit)")
                        continue
                reasons.append(f"the level V = V({xs:.4g}) runs out of x_range on the "
                               f"{'right' if sd > 0 else 'left'}")
                continue
            k = int(above[0])
            a_end, b_end = (grid[k - 1] if k else xs + sd * h), grid[k]
            xt = brentq(lambda s: float(potential(s)) - Vs, a_end, b_end, xtol=1e-15, rtol=1e-15)
            # a true turning point has V'(x_t) != 0; a second saddle at the same level
            # makes the orbit heteroclinic
            if abs(float(accel(xt))) < 1e-6 * max(1.0, abs(lam2) * abs(xt - xs)):
                reasons.append(f"the level of the saddle x = {xs:.4g} ends at another saddle "
                               f"x = {xt:.4g} (a heteroclinic orbit)")
                continue
            return _loop(system, free, accel, xs, xt, math.sqrt(lam2), delta, gamma, omega, sd,
                         n_points, rtol, solve_ivp)
    raise ValueError(f"`system` ({label}) has no homoclinic orbit: " + "; ".join(reasons) + ".")


def _describe(system):
    ps = ", ".join(f"{k}={v:g}" for k, v in system.p._asdict().items()) if system.p else ""
    return f"{system.name}({ps})" if ps else system.name


def _loop(system, free, accel, xs, xt, lam, delta, gamma, omega, side, n_points, rtol, solve_ivp):
    def rhs(t, y):
        return [y[1], float(accel(y[0]))]

    def leaving(t, y):           # x stops approaching x_s (it overshoots or turns back)
        return (y[0] - xs) * y[1]
    leaving.terminal, leaving.direction = True, 1

    t_max = 60.0 / lam
    sol = solve_ivp(rhs, (0.0, t_max), [xt, 0.0], method="DOP853", rtol=rtol, atol=1e-14,
                    events=leaving, dense_output=True)
    T = float(sol.t_events[0][0]) if sol.t_events[0].size else float(sol.t[-1])
    t_half = np.linspace(0.0, T, n_points)
    y = sol.sol(t_half)
    from scipy.integrate import simpson
    vT = float(y[1, -1])
    I = 2.0 * (simpson(y[1] ** 2, x=t_half) + vT**2 / (2 * lam))
    t = np.concatenate([-t_half[:0:-1], t_half])
    x = np.concatenate([y[:, :0:-1] * np.array([[1.0], [-1.0]]), y], axis=1)
    return Melnikov(saddle=float(xs), turning_point=float(xt), saddle_rate=float(lam), t=t, x=x,
                    damping_integral=float(I), delta=delta, gamma=gamma, omega=omega, side=side,
                    _tail=(T, vT))


# ---------------------------------------------------------------------------------------
# The splitting of the manifolds, measured on computed manifolds
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class ManifoldSplitting(Result):
    """Result of :func:`manifold_splitting`: signed gaps between the manifolds along the loop.

    Attributes
    ----------
    s : ndarray, shape (n,)
        Times along the unperturbed loop (t = 0 at its turning point) of the normal lines.
    gap : ndarray, shape (n,)
        (p_s - p_u) · n_out on each normal line: the stable manifold's crossing minus the
        unstable one's, along the outward normal of the loop (NaN where a manifold does
        not cross the line within ``reach``).  Positive everywhere: the unstable manifold
        lies inside the stable one (no homoclinic point); a negative value: they cross.
    min_gap : float
        Minimum of ``gap`` (the signed distance whose zero is the tangency).
    """

    s: np.ndarray
    gap: np.ndarray
    min_gap: float
    success: bool = True
    status: str = "measured"
    message: str = ""

    @property
    def crossed(self):
        """True when the manifolds cross on the measured stretch (min_gap < 0)."""
        return bool(self.min_gap < 0)

    def __repr__(self):
        return f"ManifoldSplitting(min gap {self.min_gap:.4g} over {self.s.size} lines)"

    def plot(self, ax=None, **kwargs):
        """Gap against the time s along the loop; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        lines = ax.plot(self.s, self.gap, **kwargs)
        ax.axhline(0, color="0.5", lw=0.8)
        ax.set_xlabel("s (time along the loop)")
        ax.set_ylabel("gap (stable − unstable)")
        return lines


def _crossing(curve, p, n, reach):
    """Signed coordinate along n of the crossing of the polyline nearest to p (or NaN)."""
    d = (curve - p[:, None])
    along = n @ d                                   # coordinate along the normal
    across = np.array([-n[1], n[0]]) @ d            # coordinate along the loop's tangent
    k = np.flatnonzero(np.sign(across[:-1]) * np.sign(across[1:]) <= 0)
    k = k[(across[k] != across[k + 1]) | (across[k] == 0)]
    if not k.size:
        return np.nan
    w = across[k] / np.where(across[k] == across[k + 1], 1.0, across[k] - across[k + 1])
    c = along[k] + w * (along[k + 1] - along[k])
    c = c[np.abs(c) <= reach]
    return float(c[np.argmin(np.abs(c))]) if c.size else np.nan


def manifold_splitting(stable, unstable, loop, s=None, *, reach=0.3):
    """Signed distance between the stable and unstable manifolds along the homoclinic loop.

    On the normal line of the unperturbed loop (``loop``, a :class:`Melnikov`) at each time
    ``s`` along it, take the crossing of the stable and of the unstable manifold nearest to
    the loop, p_s and p_u, and their difference along the outward normal n_out. Melnikov's
    theory predicts gap(s) ≈ -M(-s) / abs(f(q0(s))) to first order; its minimum changes sign at
    the tangency of the manifolds.

    Parameters
    ----------
    stable, unstable : sequence of array_like (2, n_i)
        Polylines of the manifolds on the section (e.g. ``.stable`` and ``.unstable`` of
        ``nv.saddle_manifolds``); only the branches near the loop matter.
    loop : Melnikov
        The unperturbed homoclinic loop (:func:`melnikov`).
    s : array_like, optional
        Times along the loop of the normal lines (default 41 lines over one forcing period
        centred on the turning point, where the manifolds are far from the saddle).
    reach : float
        Largest distance from the loop of a crossing that is counted.

    Returns
    -------
    ManifoldSplitting
    """
    if not isinstance(loop, Melnikov):
        raise ValueError(f"`loop` must be a Melnikov result (nv.melnikov), got "
                         f"{type(loop).__name__}.")
    reach = check_real("reach", reach, 0.0, low_open=True)
    curves = {}
    for name, branches in (("stable", stable), ("unstable", unstable)):
        if isinstance(branches, np.ndarray) and branches.ndim == 2:
            branches = [branches]
        arrs = [check_array(f"{name}[{k}]", b, ndim=2, finite=False) for k, b in enumerate(branches)]
        if not arrs or any(a.shape[0] != 2 for a in arrs):
            raise ValueError(f"`{name}` must be a non-empty list of (2, n) arrays.")
        curves[name] = arrs
    period = 2 * np.pi / loop.omega
    s = (np.linspace(-0.5 * period, 0.5 * period, 41) if s is None
         else check_array("s", s, ndim=1))
    x0 = np.interp(s, loop.t, loop.x[0])
    v0 = np.interp(s, loop.t, loop.x[1])
    a0 = np.interp(s, loop.t, np.gradient(loop.x[1], loop.t))
    centre = np.array([0.5 * (loop.saddle + loop.turning_point), 0.0])
    gap = np.full(s.size, np.nan)
    for i in range(s.size):
        p = np.array([x0[i], v0[i]])
        n = np.array([a0[i], -v0[i]])
        n /= np.linalg.norm(n)
        if n @ (p - centre) < 0:
            n = -n
        cs = [_crossing(c, p, n, reach) for c in curves["stable"]]
        cu = [_crossing(c, p, n, reach) for c in curves["unstable"]]
        cs = [c for c in cs if np.isfinite(c)]
        cu = [c for c in cu if np.isfinite(c)]
        if cs and cu:
            gap[i] = min(cs, key=abs) - min(cu, key=abs)
    ok = np.isfinite(gap)
    if not ok.any():
        return ManifoldSplitting(s=s, gap=gap, min_gap=float("nan"), success=False,
                                 status="no crossings",
                                 message="no normal line of the loop meets both manifolds "
                                         "within `reach`: compute longer manifolds.")
    # the minimum between the lines: a parabola through the lowest line and its neighbours
    k = int(np.nanargmin(gap))
    g_min = float(gap[k])
    if 0 < k < s.size - 1 and np.all(np.isfinite(gap[k - 1:k + 2])):
        g0, g1, g2 = gap[k - 1:k + 2]
        curv = g0 - 2 * g1 + g2
        if curv > 0:
            g_min = float(g1 - (g2 - g0) ** 2 / (8 * curv))
    return ManifoldSplitting(s=s, gap=gap, min_gap=g_min,
                             message=f"{int(ok.sum())} of {s.size} normal lines meet both "
                                     "manifolds.")


# ---------------------------------------------------------------------------------------
# The tangency of the manifolds, by root finding on the minimum gap
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class HomoclinicTangency(Result):
    """Result of :func:`homoclinic_tangency`.

    Attributes
    ----------
    param : str
        The parameter varied (the forcing amplitude by default).
    value : float
        Where the minimum gap between the manifolds vanishes: the first homoclinic tangency.
    melnikov_value : float
        Melnikov's first-order prediction γc (for ``param`` the forcing amplitude).
    values, gaps : ndarray
        Every parameter value tried and its minimum gap (the root finder's history).
    """

    param: str
    value: float
    melnikov_value: float
    values: np.ndarray
    gaps: np.ndarray
    success: bool = True
    status: str = "converged"
    message: str = ""

    @property
    def relative_difference(self):
        """value / melnikov_value - 1: O(δ) by Melnikov's theory."""
        return float(self.value / self.melnikov_value - 1.0)

    def __repr__(self):
        return (f"HomoclinicTangency({self.param}={self.value:.6g}, Melnikov "
                f"{self.melnikov_value:.6g}, difference {self.relative_difference:+.2%})")

    def plot(self, ax=None, **kwargs):
        """Minimum gap against the parameter, with the root; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        o = np.argsort(self.values)
        kwargs.setdefault("marker", "o")
        lines = ax.plot(self.values[o], self.gaps[o], **kwargs)
        ax.axhline(0, color="0.5", lw=0.8)
        lines.append(ax.axvline(self.melnikov_value, color="k", ls="--", lw=0.8,
                                label="Melnikov γc"))
        ax.set_xlabel(self.param)
        ax.set_ylabel("minimum gap")
        return lines


def _saddle_guess(loop, delta, gamma, omega):
    """The saddle orbit's point on the section from the linearised equation at x_s."""
    A = gamma / complex(-omega**2 - loop.saddle_rate**2, delta * omega)
    return [loop.saddle + A.real, -omega * A.imag]


def homoclinic_tangency(system, bracket=None, *, param="gamma", loop=None, steps_per_period=100,
                        n_iter=4, n_lines=41, bounds=None, rtol=3e-3):
    r"""Forcing at which the saddle's stable and unstable manifolds first touch (numerically).

    For each trial value of ``param`` the manifolds of the saddle of the stroboscopic map
    (:func:`nvlib.saddle_manifolds`, from the saddle orbit of the linearised equation) are
    grown and :func:`manifold_splitting` measures the minimum signed gap between them
    along the unperturbed loop; Brent's method finds its zero.  Melnikov's theory makes
    the result γc (1 + O(δ)): the threshold is the first term of an expansion in the small
    damping and forcing.

    Parameters
    ----------
    system : System
        The forced oscillator (as for :func:`melnikov`), e.g. the two-well Duffing.
    bracket : (float, float), optional
        Values of ``param`` with the manifolds apart (gap > 0) and crossed (gap < 0);
        default (0.8 γc, 1.25 γc) for the forcing amplitude.
    param : str
        The parameter varied (default the forcing amplitude ``gamma``).
    loop : Melnikov, optional
        The unperturbed loop (default ``melnikov(system)``).
    steps_per_period, n_iter, bounds
        Passed to :class:`~nvlib.StroboscopicMap` and :func:`nvlib.saddle_manifolds`
        (``bounds`` default: a box around the loop).
    n_lines : int
        Normal lines of :func:`manifold_splitting` (>= 5).
    rtol : float
        Relative tolerance of the root.

    Returns
    -------
    HomoclinicTangency
        ``success`` False (with the gaps at the ends) when ``bracket`` does not change sign.
    """
    from scipy.optimize import brentq
    from .manifolds import saddle_manifolds
    from .maps import StroboscopicMap
    steps_per_period = check_steps_per_period(steps_per_period)
    n_iter = check_int("n_iter", n_iter, 1, 1000)
    n_lines = check_int("n_lines", n_lines, 5, 10_000)
    rtol = check_real("rtol", rtol, 1e-8, 0.1)
    loop = melnikov(system) if loop is None else loop
    if not isinstance(loop, Melnikov):
        raise ValueError(f"`loop` must be a Melnikov result, got {type(loop).__name__}.")
    system.check_param(param)
    gc = loop.threshold_at(loop.omega, delta=loop.delta) if param == "gamma" else float("nan")
    if bracket is None:
        if param != "gamma":
            raise ValueError(f"`bracket` must be given to vary {param!r}.")
        bracket = (0.8 * gc, 1.25 * gc)
    lo, hi = check_array("bracket", bracket, shape=(2,))
    if not hi > lo:
        raise ValueError(f"`bracket` must be increasing (a, b) with b > a, got {tuple(bracket)}.")
    if bounds is None:
        x_a, x_b = sorted((loop.saddle, loop.turning_point))
        w = x_b - x_a
        vm = float(np.abs(loop.x[1]).max())
        bounds = ((x_a - 0.4 * w, x_b + 0.4 * w), (-1.6 * vm, 1.6 * vm))
    s = np.linspace(-np.pi / loop.omega, np.pi / loop.omega, n_lines)
    tried, gaps = [], []

    cache = {}

    def gap(value):
        if float(value) in cache:
            return cache[float(value)]
        sys_v = system.with_params(**{param: float(value)})
        p = sys_v.p
        P = StroboscopicMap(sys_v, steps_per_period)
        x0 = _saddle_guess(loop, float(getattr(p, "delta", loop.delta)),
                           float(getattr(p, "gamma", loop.gamma)),
                           float(getattr(p, "omega", loop.omega)))
        W = saddle_manifolds(P, x0, n_iter=n_iter, bounds=bounds)
        g = manifold_splitting(W.stable, W.unstable, loop, s).min_gap
        tried.append(float(value))
        gaps.append(g)
        cache[float(value)] = g
        return g

    g_lo, g_hi = gap(lo), gap(hi)
    if not (np.isfinite(g_lo) and np.isfinite(g_hi)) or g_lo * g_hi > 0:
        return HomoclinicTangency(param=param, value=float("nan"), melnikov_value=gc,
                                  values=np.array(tried), gaps=np.array(gaps), success=False,
                                  status="no sign change",
                                  message=f"the minimum gap is {g_lo:.3g} at {param} = {lo:g} "
                                          f"and {g_hi:.3g} at {hi:g}: widen `bracket`.")
    root = brentq(gap, lo, hi, xtol=rtol * abs(lo + hi) / 2, rtol=rtol)
    return HomoclinicTangency(param=param, value=float(root), melnikov_value=gc,
                              values=np.array(tried), gaps=np.array(gaps),
                              message=f"{len(tried)} manifold computations")
