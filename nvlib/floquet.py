r"""Floquet theory: the monodromy matrix of a periodic solution and its multipliers.

A small deviation :math:`\mathbf y = \mathbf x - \mathbf x_p` from a :math:`T`-periodic
solution :math:`\mathbf x_p(t)` of :math:`\dot{\mathbf x} = \mathbf f(t, \mathbf x)` obeys
the variational equation

.. math::

    \dot{\mathbf y} = \mathbf J(t)\,\mathbf y, \qquad
    \mathbf J(t) = \frac{\partial \mathbf f}{\partial \mathbf x}(t, \mathbf x_p(t)),

whose coefficients are :math:`T`-periodic.  Its fundamental matrix
:math:`\boldsymbol\Phi(t)` with :math:`\boldsymbol\Phi(t_0) = \mathbf I` maps
deviations over one period, :math:`\mathbf y(t_0 + T) = \boldsymbol\Phi(t_0 + T)\,
\mathbf y(t_0)`; :math:`\mathbf M = \boldsymbol\Phi(t_0 + T)` is the *monodromy matrix*.
Its eigenvalues :math:`\mu_i` (characteristic or Floquet multipliers) decide stability:
the orbit is asymptotically stable when every multiplier lies inside the unit circle, and
the way the critical multiplier leaves it names the bifurcation (Nayfeh & Balachandran
1995, sec. 5.4; Seydel 2010, ch. 7):

========================  ==============================================================
``crossing``              meaning
========================  ==============================================================
``"stable"``              all multipliers inside the unit circle
``"+1"``                  a real multiplier at or beyond +1: cyclic fold (saddle-node),
                          symmetry-breaking or transcritical bifurcation
``"-1"``                  a real multiplier at or beyond -1: period doubling (flip)
``"complex pair"``        a complex pair on or outside the circle: Neimark-Sacker (torus)
``"undefined"``           multipliers not finite (the solution or its linearisation
                          diverged), so no crossing can be named
========================  ==============================================================

For an autonomous system one multiplier is exactly +1 (the *trivial* multiplier: a shift
along the orbit is neither damped nor amplified); it is excluded from the stability test.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._validation import check_array, check_real, check_t_span, check_tolerances
from .results import Result
from .systems import System, numerical_jacobian

__all__ = ["monodromy", "FloquetResult", "classify_multipliers", "CROSSINGS",
           "simulate_variational", "VariationalSolution", "ensemble_monodromy"]

#: The values :func:`classify_multipliers` returns.
CROSSINGS = ("stable", "+1", "-1", "complex pair", "undefined")


# ---------------------------------------------------------------------------------------
# The variational integrator shared by floquet, shooting and continuation
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class VariationalSolution(Result):
    r"""Result of :func:`simulate_variational`: the state and its linearisation at ``tf``.

    Attributes
    ----------
    system : System
    x0 : ndarray, shape (n,)
        Initial state at ``t_span[0]``.
    t_span : (float, float)
        ``(t0, tf)`` in s.
    final_state : ndarray, shape (n,)
        :math:`\mathbf x(t_f)`; NaN when the integration did not reach ``tf``.
    fundamental_matrix : ndarray, shape (n, n), or None
        :math:`\boldsymbol\Phi(t_f) = \partial\mathbf x(t_f)/\partial\mathbf x_0`
        (:math:`\boldsymbol\Phi(t_0) = \mathbf I`); over one forcing period it is the
        monodromy matrix.  None without ``fundamental`` or when the integration failed.
    sensitivity : ndarray, shape (n,), or None
        :math:`\mathbf s(t_f) = \partial\mathbf x(t_f)/\partial\lambda` at fixed time, when
        ``dfdp`` was given (else None).
    status : str
        ``"completed"``, ``"escaped"`` (a state left ``abs(x_i) <= max_amplitude``, or the
        start lies beyond it) or ``"failed"`` (solver error or non-finite values).
    message : str
    nfev : int
        Evaluations of the augmented right-hand side.
    """

    system: System
    x0: np.ndarray
    t_span: tuple
    final_state: np.ndarray
    fundamental_matrix: np.ndarray | None
    sensitivity: np.ndarray | None
    status: str
    message: str
    nfev: int

    _no_plot_hint = ("Draw the multipliers of nvlib.monodromy (FloquetResult.plot) or a "
                     "trajectory from nvlib.simulate instead.")

    @property
    def success(self):
        """True when the integration reached ``tf``."""
        return self.status == "completed"

    def __repr__(self):
        return (f"VariationalSolution({self.system.name}, t_span={self.t_span}, "
                f"status={self.status!r})")


def simulate_variational(system, x0, t_span, *, fundamental=True, dfdp=None, rtol=1e-10,
                         atol=1e-12, max_amplitude=1e6):
    r"""Integrate a state together with its variational (and sensitivity) equations.

    Solves, with :func:`scipy.integrate.solve_ivp` (DOP853), the augmented system

    .. math::

        \dot{\mathbf x} = \mathbf f(t, \mathbf x), \qquad
        \dot{\boldsymbol\Phi} = \mathbf J(t, \mathbf x)\,\boldsymbol\Phi, \qquad
        \dot{\mathbf s} = \mathbf J(t, \mathbf x)\,\mathbf s
                          + \frac{\partial\mathbf f}{\partial\lambda}(t, \mathbf x),

    :math:`\mathbf x(t_0) = \mathbf x_0`, :math:`\boldsymbol\Phi(t_0) = \mathbf I`,
    :math:`\mathbf s(t_0) = \mathbf 0`, with :math:`\mathbf J = \partial\mathbf f/\partial
    \mathbf x` the system's analytic Jacobian (:meth:`~nvlib.systems.System.jacobian_function`)
    or central differences.  :math:`\boldsymbol\Phi(t_f)` is the fundamental matrix
    (state-transition matrix; over one period the monodromy matrix used by
    :func:`monodromy`, :func:`~nvlib.shooting.shoot` and
    :func:`~nvlib.continuation.continue_periodic_orbits`).

    Parameters
    ----------
    system : System
    x0 : array_like, shape (n_states,)
        Initial state at ``t0``.
    t_span : float or (float, float)
        A duration T in s (from t = 0) or ``(t0, tf)``.
    fundamental : bool
        Integrate :math:`\boldsymbol\Phi` (n^2 extra equations); False integrates the state
        alone (and the sensitivity, when ``dfdp`` is given).
    dfdp : callable, optional
        ``dfdp(t, x) -> (n,)``: :math:`\partial\mathbf f/\partial\lambda` for a parameter
        :math:`\lambda`; adds the sensitivity :math:`\mathbf s` (needs ``fundamental``).
    rtol, atol : float
        Tolerances of the integration (rtol in (0, 1), atol > 0).
    max_amplitude : float
        The integration stops, reported as ``status="escaped"``, when a state leaves
        ``abs(x_i) <= max_amplitude``.

    Returns
    -------
    VariationalSolution
        An escape or a failed integration is reported on the result (``success=False``,
        NaN ``final_state``), never raised.

    Raises
    ------
    ValueError
        For a malformed ``x0`` or ``t_span``, tolerances out of range, or ``dfdp`` that is
        not callable.

    Notes
    -----
    For a constant Jacobian :math:`\mathbf A` (a linear system),
    :math:`\boldsymbol\Phi(t) = e^{\mathbf A (t - t_0)}`; in general Liouville's formula
    :math:`\det\boldsymbol\Phi(t) = \exp\int_{t_0}^{t}\operatorname{tr}\mathbf J\,d\tau`
    holds.  Nayfeh & Balachandran (1995), *Applied Nonlinear Dynamics*, sec. 3.4;
    Seydel (2010), *Practical Bifurcation and Stability Analysis*, sec. 7.1.

    Examples
    --------
    The undamped unit oscillator x'' + x = 0 rotates the phase plane:

    >>> import numpy as np, nvlib as nv
    >>> sol = nv.simulate_variational(nv.LinearSDOF(), [1.0, 0.0], np.pi / 2)
    >>> np.round(sol.fundamental_matrix, 8)
    array([[ 0.,  1.],
           [-1.,  0.]])
    """
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System, got {type(system).__name__}.")
    x0 = check_array("x0", x0, ndim=1, finite=False)
    if x0.size != system.n_states:
        raise ValueError(f"`x0` must have {system.n_states} components ({', '.join(system.states)}), "
                         f"got {x0.size}.")
    t0, tf = check_t_span(t_span)
    rtol, atol = check_tolerances(rtol, atol)
    max_amplitude = check_real("max_amplitude", max_amplitude, 0, low_open=True)
    if dfdp is not None and not callable(dfdp):
        raise ValueError(f"`dfdp` must be callable as dfdp(t, x) -> (n,), got {dfdp!r}.")
    if dfdp is not None and not fundamental:
        raise ValueError("`dfdp` needs `fundamental=True` (the sensitivity uses the Jacobian).")
    n = system.n_states
    nan_state = np.full(n, np.nan)

    def result(status, message, xT=nan_state, M=None, S=None, nfev=0):
        return VariationalSolution(system=system, x0=x0.copy(), t_span=(t0, tf),
                                   final_state=xT, fundamental_matrix=M, sensitivity=S,
                                   status=status, message=message, nfev=int(nfev))

    if not np.all(np.isfinite(x0)) or np.max(np.abs(x0)) > max_amplitude:
        return result("escaped", f"the initial state {x0} lies beyond |x_i| <= {max_amplitude:g}.")
    rule, p = system.rule, system.p
    jac_rule = system.jacobian_function()

    def jac(t, x):
        if jac_rule is not None:
            return np.asarray(jac_rule(t, x, p), dtype=float)
        return numerical_jacobian(rule, t, x, p)

    if not fundamental:
        def fun(t, y):
            return np.asarray(rule(t, y, p), dtype=float)
        y0 = x0
    elif dfdp is None:
        def fun(t, y):
            x = y[:n]
            phi = y[n:].reshape(n, n)
            f = np.asarray(rule(t, x, p), dtype=float)
            return np.concatenate([f, (jac(t, x) @ phi).ravel()])
        y0 = np.concatenate([x0, np.eye(n).ravel()])
    else:
        def fun(t, y):
            x = y[:n]
            phi = y[n:n + n * n].reshape(n, n)
            s = y[n + n * n:]
            f = np.asarray(rule(t, x, p), dtype=float)
            J = jac(t, x)
            return np.concatenate([f, (J @ phi).ravel(),
                                   J @ s + np.asarray(dfdp(t, x), dtype=float)])
        y0 = np.concatenate([x0, np.eye(n).ravel(), np.zeros(n)])

    def escape(t, y):
        return max_amplitude - np.max(np.abs(y[:n]))
    escape.terminal = True

    from scipy.integrate import solve_ivp
    with np.errstate(all="ignore"):
        sol = solve_ivp(fun, (t0, tf), y0, method="DOP853", rtol=rtol, atol=atol,
                        events=escape)
    y_end = sol.y[:, -1] if sol.y.size else np.full(y0.size, np.nan)
    if sol.status == 1:
        t_esc = float(sol.t_events[0][0])
        return result("escaped", f"the solution escaped |x_i| <= {max_amplitude:g} at "
                      f"t = {t_esc:.6g} before reaching t = {tf:.6g}.", nfev=sol.nfev)
    if sol.status != 0 or not np.all(np.isfinite(y_end)):
        return result("failed", f"the integration failed: {sol.message}", nfev=sol.nfev)
    xT = y_end[:n].copy()
    M = y_end[n:n + n * n].reshape(n, n).copy() if fundamental else None
    S = y_end[n + n * n:].copy() if dfdp is not None else None
    return result("completed", f"reached t = {tf:.6g}.", xT, M, S, sol.nfev)


# ---------------------------------------------------------------------------------------
# Classification
# ---------------------------------------------------------------------------------------
def _sort_multipliers(mu):
    mu = np.asarray(mu, dtype=complex)
    order = np.lexsort((-mu.imag, -mu.real, -np.round(np.abs(mu), 12)))
    return mu[order]


def _trivial_index(mu):
    return int(np.argmin(np.abs(mu - 1.0)))


def classify_multipliers(mu, tol=1e-6, exclude_trivial=False):
    r"""Name how the critical Floquet multiplier sits relative to the unit circle.

    The critical multiplier is the one of largest modulus among those on or outside the
    unit circle, :math:`\lvert\mu\rvert \ge 1 - \text{tol}`.

    Parameters
    ----------
    mu : array_like, shape (n,)
        Multipliers (eigenvalues of the monodromy matrix, or of the Jacobian of a map).
    tol : float
        Width of the band around the unit circle that counts as "on" it, and the size of
        the imaginary part below which a multiplier counts as real (relative to
        :math:`\max(1, \lvert\mu\rvert)`).  ``0 < tol < 1``.
    exclude_trivial : bool
        Drop the multiplier closest to +1 first: the trivial multiplier of a periodic orbit
        of an autonomous system.

    Returns
    -------
    str
        ``"stable"`` (every multiplier has :math:`\lvert\mu\rvert < 1 - \text{tol}`),
        ``"+1"`` (critical multiplier real and positive: cyclic fold, symmetry-breaking or
        transcritical bifurcation), ``"-1"`` (real and negative: period doubling),
        ``"complex pair"`` (Neimark-Sacker) or ``"undefined"`` (a multiplier is NaN or
        infinite: the linearisation failed or overflowed, so nothing can be said).

    Raises
    ------
    ValueError
        For an empty or non 1-D ``mu`` or ``tol`` outside (0, 1).

    Notes
    -----
    Seydel (2010), *Practical Bifurcation and Stability Analysis*, sec. 7.4; Nayfeh &
    Balachandran (1995), *Applied Nonlinear Dynamics*, sec. 5.4.  A multiplier beyond the
    circle is labelled by the point through which it left: an orbit with a real
    multiplier 3.2 is classified ``"+1"``.

    Examples
    --------
    >>> classify_multipliers([-1.4, 0.2])
    '-1'
    >>> classify_multipliers([1.0, 0.3], exclude_trivial=True)
    'stable'
    """
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    mu = check_array("mu", np.atleast_1d(np.asarray(mu, dtype=complex)), ndim=1,
                     finite=False, dtype=complex)
    if not np.all(np.isfinite(mu)):
        return "undefined"
    if exclude_trivial:
        mu = np.delete(mu, _trivial_index(mu))
        if mu.size == 0:
            return "stable"
    mod = np.abs(mu)
    if not np.any(mod >= 1 - tol):
        return "stable"
    m = mu[int(np.argmax(mod))]
    if abs(m.imag) > tol * max(1.0, abs(m)):
        return "complex pair"
    return "+1" if m.real > 0 else "-1"


# ---------------------------------------------------------------------------------------
# The result
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class FloquetResult(Result):
    r"""Monodromy matrix and Floquet multipliers of one periodic solution.

    Attributes
    ----------
    system : System
        The system whose variational equation was integrated.
    x0 : ndarray, shape (n,)
        Initial state of the orbit at ``t0``.
    period : float
        Period :math:`T` in s.
    t0 : float
        Initial time in s (for a forced system the monodromy depends on the phase).
    monodromy : ndarray, shape (n, n)
        :math:`\mathbf M = \boldsymbol\Phi(t_0 + T)`; NaN when the integration failed.
    final_state : ndarray, shape (n,)
        :math:`\mathbf x(t_0 + T)`; equals ``x0`` when the orbit is really periodic.
    multipliers : ndarray of complex, shape (n,)
        Eigenvalues of ``monodromy``, by modulus, largest first.
    exponents : ndarray of complex, shape (n,)
        Floquet (characteristic) exponents :math:`\ln(\mu)/T` in 1/s (principal branch).
    autonomous : bool
        Whether a trivial multiplier +1 is expected (and excluded from ``stable``).
    trivial_index : int or None
        Index in ``multipliers`` of the trivial multiplier (closest to +1), or None.
    stable : bool
        Every (non-trivial) multiplier satisfies :math:`\lvert\mu\rvert < 1 - \text{tol}`.
    crossing : str
        :func:`classify_multipliers` of the (non-trivial) multipliers.
    tol : float
        Tolerance of ``stable`` and ``crossing``.
    success : bool
        False when the integration escaped or failed; ``message`` says why.
    status : str
        ``"completed"``, ``"escaped"``, ``"failed"`` or (from :func:`monodromy`)
        ``"not_closed"``: the start is not on a periodic orbit of a nonlinear system.
    message : str
    nfev : int
        Right-hand-side evaluations of the augmented system.
    """

    system: System
    x0: np.ndarray
    period: float
    t0: float
    monodromy: np.ndarray
    final_state: np.ndarray
    multipliers: np.ndarray
    exponents: np.ndarray
    autonomous: bool
    trivial_index: int | None
    stable: bool
    crossing: str
    tol: float
    success: bool
    status: str
    message: str
    nfev: int = 0

    @property
    def nontrivial_multipliers(self):
        """``multipliers`` without the trivial one (all of them for a forced system)."""
        if self.trivial_index is None:
            return self.multipliers.copy()
        return np.delete(self.multipliers, self.trivial_index)

    @property
    def spectral_radius(self):
        """Largest modulus of the non-trivial multipliers."""
        mu = self.nontrivial_multipliers
        return float(np.max(np.abs(mu))) if mu.size else 0.0

    def __repr__(self):
        mu = ", ".join(f"{m.real:.6g}{m.imag:+.3g}j" if abs(m.imag) > 1e-12 else f"{m.real:.6g}"
                       for m in self.multipliers)
        return (f"FloquetResult(T={self.period:.6g}, multipliers=[{mu}], "
                f"crossing={self.crossing!r}, status={self.status!r})")

    @classmethod
    def from_solution(cls, solution, autonomous, tol=1e-6):
        """The Floquet result of a :class:`VariationalSolution` over one period.

        ``solution`` comes from :func:`simulate_variational` over ``(t0, t0 + T)``;
        ``autonomous`` excludes the trivial multiplier +1 from the stability test;
        ``tol`` as in :func:`classify_multipliers`.  A failed integration gives a result
        with NaN multipliers and ``success=False``.
        """
        return _floquet_result(solution, bool(autonomous), tol)


    def plot(self, ax=None, color="tab:red", **kwargs):
        """Draw the multipliers in the complex plane with the unit circle.

        The trivial multiplier (autonomous systems) is drawn as an open circle, the others
        as crosses.  Returns the list of artists.
        """
        from .plotting import get_ax
        ax = get_ax(ax)
        th = np.linspace(0, 2 * np.pi, 361)
        artists = ax.plot(np.cos(th), np.sin(th), color="0.5", lw=1.0, label="unit circle")
        artists += ax.plot([-1.0, 1.0], [0.0, 0.0], linestyle="none", marker="|",
                           color="0.5", markersize=10)
        mu = self.multipliers
        keep = np.ones(mu.size, bool)
        if self.trivial_index is not None:
            keep[self.trivial_index] = False
            m = mu[self.trivial_index]
            artists += ax.plot([m.real], [m.imag], "o", markerfacecolor="white", color=color,
                               label="trivial multiplier")
        kwargs.setdefault("label", "multipliers")
        artists += ax.plot(mu[keep].real, mu[keep].imag, "x", color=color, markersize=9,
                           mew=2, linestyle="none", **kwargs)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("Re μ")
        ax.set_ylabel("Im μ")
        ax.set_title(f"Floquet multipliers ({self.crossing})")
        return artists


def _floquet_result(flow, autonomous, tol):
    system, x0 = flow.system, flow.x0
    t0, T = flow.t_span[0], flow.t_span[1] - flow.t_span[0]
    n = system.n_states
    if flow.success:
        M = flow.fundamental_matrix
        with np.errstate(all="ignore"):
            mu = _sort_multipliers(np.linalg.eigvals(M))
            expo = np.log(mu) / T
        trivial = _trivial_index(mu) if autonomous else None
        crossing = classify_multipliers(mu, tol, exclude_trivial=trivial is not None)
        rest = np.delete(mu, trivial) if trivial is not None else mu
        stable = bool(np.all(np.isfinite(rest)) and np.all(np.abs(rest) < 1 - tol))
        success, status, message = True, "completed", "monodromy matrix computed over one period."
        if trivial is not None and abs(mu[trivial] - 1) > math.sqrt(tol):
            message += (f" No multiplier is close to +1 (nearest {mu[trivial]:.6g}): x0 is "
                        f"probably not on an orbit of period {T:.6g}.")
    else:
        M = np.full((n, n), np.nan)
        mu = np.full(n, np.nan + 0j)
        expo = mu.copy()
        trivial, crossing, stable = None, "undefined", False
        success, status, message = False, flow.status, "no monodromy matrix: " + flow.message
    return FloquetResult(system=system, x0=np.array(x0, dtype=float), period=float(T),
                         t0=float(t0), monodromy=M, final_state=flow.final_state,
                         multipliers=mu, exponents=expo, autonomous=bool(autonomous),
                         trivial_index=trivial, stable=stable, crossing=crossing, tol=tol,
                         success=success, status=status, message=message, nfev=flow.nfev)


def monodromy(system, x0, period=None, *, t0=0.0, rtol=1e-10, atol=1e-12, autonomous=None,
              tol=1e-6, max_amplitude=1e6):
    r"""Monodromy matrix and Floquet multipliers of the solution through ``x0``.

    Integrates, with :func:`scipy.integrate.solve_ivp` (DOP853), the state together with
    the variational equation over one period,

    .. math::

        \dot{\mathbf x} = \mathbf f(t, \mathbf x), \qquad
        \dot{\boldsymbol\Phi} = \mathbf J(t, \mathbf x)\,\boldsymbol\Phi, \qquad
        \mathbf x(t_0) = \mathbf x_0, \quad \boldsymbol\Phi(t_0) = \mathbf I,

    and returns :math:`\mathbf M = \boldsymbol\Phi(t_0 + T)` with its eigenvalues
    :math:`\mu_i = e^{\rho_i T}` (Floquet multipliers, exponents :math:`\rho_i`).  The
    Jacobian :math:`\mathbf J` is ``system``'s analytic one when it has one, else central
    differences.

    Parameters
    ----------
    system : System
        Any nvlib system.
    x0 : array_like, shape (n_states,)
        A point of the periodic solution at time ``t0`` (use :func:`nvlib.shooting.shoot`
        to find one).  For a linear system with periodic coefficients any state will do:
        the variational equation does not depend on it.
    period : float, optional
        Period :math:`T` in s (> 0).  Default ``system.period`` (the forcing period);
        required for an autonomous system, whose orbit period is not known in advance.
    t0 : float
        Initial time in s.
    rtol, atol : float
        Tolerances of the integration.
    autonomous : bool, optional
        Expect and exclude a trivial multiplier +1.  Default: ``system.period is None``.
        Pass ``False`` for a time-dependent :class:`~nvlib.systems.System` built without
        ``period``.
    tol : float
        Band around the unit circle for ``stable`` and ``crossing`` (see
        :func:`classify_multipliers`).
    max_amplitude : float
        The integration stops, reported as ``status="escaped"``, when a state leaves
        ``abs(x_i) <= max_amplitude``.

    Returns
    -------
    FloquetResult

    Raises
    ------
    ValueError
        For a malformed ``x0`` (wrong length, NaN), a period that is not > 0 (or missing for
        an autonomous system) or tolerances out of range.  An integration that escapes or
        fails is reported on the result (``success=False``), not raised.

    Notes
    -----
    Nayfeh & Balachandran (1995), *Applied Nonlinear Dynamics*, sec. 3.4 and 5.4;
    Seydel (2010), *Practical Bifurcation and Stability Analysis*, sec. 7.1-7.4.  Two
    checks that always hold: Liouville's formula
    :math:`\det\mathbf M = \exp\int_{t_0}^{t_0+T}\operatorname{tr}\mathbf J\,dt`, and for a
    constant Jacobian :math:`\mathbf A`, :math:`\mathbf M = e^{\mathbf A T}`.

    Examples
    --------
    Mathieu's equation :math:`y'' + (a - 2q\cos 2t)\,y = 0` inside its first instability
    tongue (a = 1, q = 1) has a real multiplier beyond -1:

    >>> import nvlib as nv
    >>> from nvlib.floquet import monodromy
    >>> mathieu = nv.Hill(delta=1.0, eps1=-2.0, eps2=0.0, Omega=2.0)     # period pi
    >>> fl = monodromy(mathieu, [1.0, 0.0])
    >>> fl.crossing, bool(fl.multipliers[0].real < -1)
    ('-1', True)
    """
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System, got {type(system).__name__}.")
    rtol, atol, tol = check_tolerances(rtol, atol, tol)
    x0 = system.check_state(x0, "x0")
    if period is None:
        period = system.period
        if period is None:
            raise ValueError(f"`period` is required: {system.name} is autonomous "
                             "(system.period is None); pass the orbit period in s (> 0).")
    period = check_real("period", period, 0, low_open=True)
    t0 = check_real("t0", t0)
    max_amplitude = check_real("max_amplitude", max_amplitude, 0, low_open=True)
    if autonomous is None:
        autonomous = system.period is None
    flow = simulate_variational(system, x0, (t0, t0 + period), rtol=rtol, atol=atol,
                                max_amplitude=max_amplitude)
    result = FloquetResult.from_solution(flow, bool(autonomous), tol)
    if result.success:
        gap = float(np.max(np.abs(result.final_state - x0)))
        if gap > 1e-6 * (1.0 + float(np.max(np.abs(x0)))) and \
                not _linear_in_state(system, t0, x0, period):
            import dataclasses
            result = dataclasses.replace(
                result, success=False, status="not_closed",
                message=(f"x(t0 + T) differs from x0 by {gap:.3g}: x0 is not on a "
                         f"{period:.6g}-periodic orbit, so these multipliers describe the "
                         "linearisation along a transient, not an orbit's stability; start "
                         "from a periodic state (nv.shoot, or the end of a long simulation)."))
    return result


def _linear_in_state(system, t0, x0, period):
    """True when the Jacobian does not depend on the state (a linear system, e.g. Mathieu):
    then the monodromy of the trivial orbit x = 0 comes out from any start."""
    try:
        for t in (t0, t0 + period / 3):
            J1 = system.jacobian(t, x0)
            J2 = system.jacobian(t, 2.0 * np.asarray(x0) + 1.0)
            if not np.allclose(J1, J2, rtol=1e-8, atol=1e-10):
                return False
        return True
    except Exception:                                          # noqa: BLE001 - be safe
        return False


# ---------------------------------------------------------------------------------------
# Monodromy matrices of a linear periodic system at many parameter values at once
# ---------------------------------------------------------------------------------------
def _ensemble_chunk(args):
    system, swept, period, t0, n_steps, max_amplitude = args
    from .ensemble import integrate_ensemble
    n = system.n_states
    n_pts = next(iter(swept.values())).size if swept else 1
    x0 = np.tile(np.eye(n), (1, n_pts))                         # columns e_1..e_n per point
    params = {k: np.repeat(v, n) for k, v in swept.items()}
    res = integrate_ensemble(system, x0, (t0, t0 + period), period / n_steps, params=params,
                             max_amplitude=max_amplitude, max_work=1e12)
    xT = res.final_state.reshape(n, n_pts, n)                   # (row i, point, column j)
    return np.transpose(xT, (0, 2, 1))                           # (i, j, point)


def ensemble_monodromy(system, params=None, period=None, *, steps_per_period=None, t0=0.0,
                       max_amplitude=1e200, chunk_size=20000, executor=None, progress=False):
    r"""Monodromy matrices of a *linear* periodic system at many parameter values at once.

    For :math:`\dot{\mathbf x} = \mathbf A(t; \mathbf p)\,\mathbf x` with
    :math:`\mathbf A` of period :math:`T`, the columns of
    :math:`\mathbf M(\mathbf p) = \boldsymbol\Phi(t_0 + T)` are the solutions started from
    the unit vectors.  All of them, for every parameter point, are integrated as one
    ensemble (:func:`nvlib.integrate_ensemble`, fixed-step RK4, the compiled kernel when the
    rule compiles): ``n_states`` members per point.

    Parameters
    ----------
    system : System
        Linear and homogeneous in the state (e.g. :class:`~nvlib.models.StandardMathieu`
        with ``gamma = 0``); checked at one point.
    params : dict of array_like, optional
        Parameter values per point (each of shape (N,), or scalars broadcast to the
        longest); default: the system's own values (N = 1).
    period : float, optional
        Period :math:`T` in s (> 0); default ``system.period``.
    steps_per_period : int, optional
        RK4 steps per period (>= 4); default from the fastest frequency scale of
        :math:`\mathbf A` (about 0.05 rad per step), at least 64.
    t0 : float
        Initial time in s.
    max_amplitude : float
        Escape box of the ensemble (members beyond it give NaN entries).
    chunk_size : int
        Points per ensemble call (> 0); the chunks go to ``executor`` when one is given.
    executor : concurrent.futures.Executor-like, optional
        Runs the chunks (default: serially).
    progress : bool
        Show a progress bar over the chunks.

    Returns
    -------
    ndarray, shape (n_states, n_states, N)
        ``M[:, :, k]`` is the monodromy matrix at point k.

    Examples
    --------
    >>> import nvlib as nv
    >>> M = nv.ensemble_monodromy(nv.StandardMathieu(), {"a": [1.0, 4.0], "q": 0.0})
    >>> np.round(np.trace(M), 6)                                  # 2 cos(pi sqrt(a))
    array([-2.,  2.])
    """
    from ._validation import check_int, progress_bar
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System, got {type(system).__name__}.")
    if period is None:
        period = system.period
        if period is None:
            raise ValueError("`period` is required: the system has no period; pass T in s (> 0).")
    period = check_real("period", period, 0, low_open=True)
    t0 = check_real("t0", t0)
    chunk_size = check_int("chunk_size", chunk_size, 1)          # > N: one chunk
    params = dict(params or {})
    arrays = {}
    for key, val in params.items():
        system.check_param(key, "params")
        arrays[key] = check_array(f"params[{key!r}]", val, ndim=(0, 1), min_size=1)
    N = max([a.size for a in arrays.values()], default=1)
    for key, arr in arrays.items():
        if arr.size not in (1, N):
            raise ValueError(f"`params[{key!r}]` must have 1 or {N} values, got {arr.size}.")
        arrays[key] = np.broadcast_to(arr.ravel(), (N,)).astype(float)
    n = system.n_states
    x_test = np.linspace(0.3, 1.1, n)
    probe = system.with_params(**{k: float(v[0]) for k, v in arrays.items()}) if arrays else system
    if not _linear_in_state(probe, t0, x_test, period):
        raise ValueError(f"`system` must be linear in the state (its Jacobian may not depend on "
                         f"x) for ensemble_monodromy; {system.name} is not: use "
                         "nv.monodromy along a periodic orbit instead.")
    if steps_per_period is None:
        scale = 0.0
        # fastest rate: the Jacobian's largest eigenvalue modulus over a period, at the
        # points where any swept parameter is largest in magnitude (and the two ends)
        idx = np.unique([0, N - 1] + [int(np.argmax(np.abs(v))) for v in arrays.values()])
        for k in idx:
            sysk = system.with_params(**{kk: float(v[k]) for kk, v in arrays.items()})
            for t in np.linspace(t0, t0 + period, 9):
                J = np.asarray(sysk.jacobian(t, x_test), dtype=float)
                scale = max(scale, float(np.abs(np.linalg.eigvals(J)).max()))
        steps_per_period = max(64, int(math.ceil(period * scale / 0.05)))
    else:
        from ._validation import check_steps_per_period
        steps_per_period = check_steps_per_period(steps_per_period)
    max_amplitude = check_real("max_amplitude", max_amplitude, 0, low_open=True)
    from ._validation import check_work
    check_work(N * steps_per_period * n, ("params", "steps_per_period"), what="member-steps")
    starts = list(range(0, N, chunk_size))
    jobs = [(system, {k: v[s:s + chunk_size] for k, v in arrays.items()}, period, t0,
             steps_per_period, max_amplitude) for s in starts]
    if executor is None:
        parts = [_ensemble_chunk(j) for j in progress_bar(jobs, progress, total=len(jobs),
                                                           desc="monodromy")]
    else:
        from ._fast import _wait_for_warm_up
        _wait_for_warm_up()                  # never fork a process pool mid numba start-up
        futures = [executor.submit(_ensemble_chunk, j) for j in jobs]
        parts = [f.result() for f in progress_bar(futures, progress, total=len(jobs),
                                                  desc="monodromy")]
    return np.concatenate(parts, axis=2)
