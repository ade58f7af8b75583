"""Fixed points: location, linearisation and classification (lecture 1.3, Module 4).

For x' = F(x; m), a fixed point x0 solves F(x0) = 0; small deviations obey
dx' = A dx with A the Jacobian at x0, and the eigenvalues of A classify the point.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._validation import check_array, check_real
from .results import Result
from .systems import System

__all__ = ["classify_eigenvalues", "classify_map_multipliers", "FixedPoint", "find_fixed_point", "find_fixed_points",
           "linear_flow", "FIXED_POINT_GALLERY"]


def classify_eigenvalues(eigenvalues, tol=1e-9):
    """Name the type of a fixed point from the eigenvalues of its Jacobian.

    Returns one of ``"stable node"``, ``"stable focus"``, ``"unstable node"``,
    ``"unstable focus"``, ``"saddle"`` (the hyperbolic types), ``"centre"`` (all
    eigenvalues purely imaginary), ``"marginally stable"`` (some real parts zero, the rest
    negative), ``"non-hyperbolic unstable"`` (a zero real part with a positive one) or
    ``"degenerate"`` (only zero eigenvalues).

    A real part counts as zero when ``|Re| <= tol * max(1, max |lambda|)``.  A linear
    "centre" survives nonlinear terms only for conservative systems (energy argument).
    """
    lam = np.atleast_1d(np.asarray(eigenvalues, dtype=complex))
    if lam.ndim != 1 or lam.size == 0 or not np.all(np.isfinite(lam)):
        raise ValueError("`eigenvalues` must be a non-empty 1-D array of finite numbers.")
    scale = tol * max(1.0, float(np.abs(lam).max()))
    re, im = lam.real, lam.imag
    pos, neg, zero = re > scale, re < -scale, np.abs(re) <= scale
    oscill = np.any(np.abs(im) > scale)
    if not zero.any():
        if pos.any() and neg.any():
            return "saddle"
        kind = "focus" if oscill else "node"
        return f"stable {kind}" if neg.all() else f"unstable {kind}"
    if pos.any():
        return "non-hyperbolic unstable"
    if zero.all():
        return "centre" if np.all(np.abs(im) > scale) else "degenerate"
    return "marginally stable"


@dataclass(frozen=True, repr=False)
class FixedPoint(Result):
    """A fixed point with its linearisation.

    Attributes
    ----------
    x : ndarray
        Location.
    jacobian : ndarray
        A = dF/dx at ``x``.
    eigenvalues, eigenvectors : ndarray
        Of ``jacobian`` (eigenvectors as columns).
    kind : str
        From :func:`classify_eigenvalues`.
    stable : bool
        Asymptotically stable (all real parts negative).
    hyperbolic : bool
        No eigenvalue on the imaginary axis.
    success : bool
        Whether the root finder converged; ``message`` says why not.
    message : str
    system : System
    status : str
        ``"converged"``, ``"stagnated"`` (the root finder stopped above the tolerance: no
        fixed point near the guess, or a non-zero local minimum of abs(F)), ``"max_iter"``,
        ``"runaway"`` (an iterate left 10^6 max(1, max abs(x0))) or ``"non_finite"`` (F is
        not finite at an iterate), as for :func:`nvlib.shoot`.
    """

    x: np.ndarray
    jacobian: np.ndarray
    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    kind: str
    stable: bool
    hyperbolic: bool
    success: bool
    message: str
    system: System
    status: str = "converged"

    def __repr__(self):
        loc = ", ".join(f"{v:.6g}" for v in self.x)
        tail = "" if self.success else f", status={self.status!r}"
        return f"FixedPoint(x=[{loc}], kind={self.kind!r}{tail})"

    def plot(self, ax=None, span=1.0, density=1.0, eigen_directions=True):
        """Local phase portrait (planar systems): streamlines, the point, eigen-directions.

        Returns the list of artists: the streamlines, the eigen-direction lines, the
        marker; the axes are titled with the point's ``kind``.
        """
        from .plotting import get_ax, plot_fixed_point, plot_vector_field
        ax = get_ax(ax)
        x0, y0 = self.x[:2]
        stream = plot_vector_field(self.system, (x0 - span, x0 + span), (y0 - span, y0 + span),
                                   ax=ax, density=density)
        artists = [stream.lines]
        if eigen_directions:
            for lam, vec in zip(self.eigenvalues, self.eigenvectors.T):
                if abs(lam.imag) < 1e-12 and np.all(np.abs(vec.imag) < 1e-12):
                    v = vec.real / np.linalg.norm(vec.real) * span
                    style = "-" if lam.real < 0 else "--"
                    artists += ax.plot([x0 - v[0], x0 + v[0]], [y0 - v[1], y0 + v[1]], style,
                                       color="tab:red", lw=1.5)
        artists += plot_fixed_point(x0, y0, self.stable, ax=ax)
        ax.set_title(self.kind)
        return artists


def classify_map_multipliers(multipliers, tol=1e-9):
    """Type of a fixed point of a map from the eigenvalues (multipliers) of its Jacobian.

    ``"stable node"`` / ``"stable focus"`` (all ``abs(mu) < 1``; focus if complex),
    ``"unstable node"`` / ``"unstable focus"`` (all ``abs(mu) > 1``), ``"saddle"`` (some inside,
    some outside) or ``"non-hyperbolic"`` (a multiplier on the unit circle).
    """
    mu = np.atleast_1d(np.asarray(multipliers, dtype=complex))
    if mu.size == 0 or not np.all(np.isfinite(mu)):
        raise ValueError("`multipliers` must be a non-empty array of finite numbers.")
    r = np.abs(mu)
    if np.any(np.abs(r - 1) <= tol):
        return "non-hyperbolic"
    inside, outside = r < 1, r > 1
    if inside.any() and outside.any():
        return "saddle"
    kind = "focus" if np.any(np.abs(mu.imag) > tol) else "node"
    return f"stable {kind}" if inside.all() else f"unstable {kind}"


def _make_fixed_point(system, x, t, success, message, status="converged", J=None):
    if J is None:
        J = system.jacobian(t, x)
    lam, vec = np.linalg.eig(J)
    if getattr(system, "is_map", False):        # eigenvalues are multipliers
        kind = classify_map_multipliers(lam)
        r = np.abs(lam)
        return FixedPoint(x=np.asarray(x, float), jacobian=J, eigenvalues=lam, eigenvectors=vec,
                          kind=kind, stable=bool(np.all(r < 1 - 1e-9)),
                          hyperbolic=bool(np.all(np.abs(r - 1) > 1e-9)), success=success,
                          message=message, system=system, status=status)
    kind = classify_eigenvalues(lam)
    scale = 1e-9 * max(1.0, float(np.abs(lam).max()))
    return FixedPoint(x=np.asarray(x, float), jacobian=J, eigenvalues=lam, eigenvectors=vec,
                      kind=kind, stable=bool(np.all(lam.real < -scale)),
                      hyperbolic=bool(np.all(np.abs(lam.real) > scale)), success=success,
                      message=message, system=system, status=status)


#: an iterate beyond this many times max(1, max abs(x0)) is a runaway (no fixed point near)
_RUNAWAY = 1e6
#: a residual below this times max(1, max abs(A) max(1, max abs(x))) is rounding level
_ROUNDING = 64 * float(np.finfo(float).eps)


class _Stop(Exception):
    def __init__(self, status, message, x):
        super().__init__(message)
        self.status, self.message, self.x = status, message, x


def find_fixed_point(system, x0, t=0.0, tol=1e-12):
    r"""Solve F(x) = 0 from ``x0`` with :func:`scipy.optimize.root` and classify it.

    For a forced system the field is frozen at time ``t``. For a map (``system.is_map``,
    e.g. a :class:`~nvlib.maps.StroboscopicMap`, whose fixed points are the periodic
    orbits of the flow) the equation is g(x) - x = 0 and the eigenvalues are the
    multipliers of the Jacobian, classified by :func:`classify_map_multipliers`.

    **Accepted** when the root finder converged with
    :math:`\max_i\lvert F_i\rvert < 10^{-8}\max(1, \max_i\lvert x_i\rvert)`, or
    whatever the root finder says (e.g. MINPACK's "not making good progress", which it
    reports at a residual of 1e-16 when a multiplier is in the hundreds) when the residual
    is at rounding level for the scale of F,

    .. math::

        \max_i\lvert F_i(x)\rvert \le 64\,\varepsilon\,\max\bigl(1,\;
        \lVert A\rVert_{\max}\max(1, \max_i\lvert x_i\rvert)\bigr),

    :math:`\varepsilon` the machine epsilon and A the Jacobian at x: a change of x by
    one unit in the last place changes F by about that much, so no smaller residual can be
    asked for.  Failures are reported on the result (``success=False``, ``status`` and a
    ``message`` saying why), not raised: ``"runaway"`` when an iterate leaves
    :math:`10^6\max(1, \max_i\lvert x_{0,i}\rvert)`, ``"non_finite"`` when F is not
    finite at an iterate, ``"stagnated"`` or ``"max_iter"`` when the root finder stops
    above the tolerance.

    Examples
    --------
    >>> import nvlib as nv
    >>> fp = nv.find_fixed_point(nv.Duffing(delta=0.1, alpha=-1, beta=1), [0.8, 0.1])
    >>> fp.x.round(6), fp.kind
    (array([1., 0.]), 'stable focus')
    """
    x0 = system.check_state(x0, "x0")
    t = check_real("t", t)
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    if getattr(system, "is_map", False):
        eye = np.eye(system.n_states)

        def F(x):
            return system.image(x) - x
        jac = (lambda x: system.jacobian(t, x) - eye) if system.has_jacobian else None
    else:
        def F(x):
            return system.rhs(t, x)
        jac = (lambda x: system.jacobian(t, x)) if system.has_jacobian else None
    limit = _RUNAWAY * max(1.0, float(np.abs(x0).max()))

    def residual_fn(x):                      # cheap checks: called at every iterate
        xmax = float(np.abs(x).max())
        if not xmax <= limit:
            raise _Stop("runaway", f"no fixed point found from {x0}: the iterate ran away to "
                        f"max |x| = {xmax:.3g}, beyond {_RUNAWAY:.0e} times the guess (no "
                        "fixed point near it).", np.array(x, float))
        r = np.asarray(F(x), float)
        if not math.isfinite(r.sum()):            # NaN or inf anywhere (one reduction)
            raise _Stop("non_finite", f"no fixed point found from {x0}: F is not finite at "
                        f"the iterate {np.asarray(x)} (the field overflows or is undefined "
                        "there).", np.array(x, float))
        return r

    stop = None
    with np.errstate(all="ignore"):
        from scipy.optimize import root
        try:
            sol = root(residual_fn, x0, jac=jac, tol=tol)
            x = sol.x
        except _Stop as exc:
            stop, x = exc, exc.x
    if stop is not None:
        with np.errstate(all="ignore"):
            J = system.jacobian(t, x) if np.all(np.isfinite(x)) else None
        if J is None or not np.all(np.isfinite(J)):
            return _unknown_fixed_point(system, x, stop.message, stop.status)
        return _make_fixed_point(system, x, t, False, stop.message, stop.status, J)
    with np.errstate(all="ignore"):                  # x was evaluated: finite
        r = np.asarray(F(x), float)
        J = system.jacobian(t, x)
    residual = float(np.abs(r).max())
    if not (math.isfinite(residual) and math.isfinite(float(np.abs(J).sum()))):
        return _unknown_fixed_point(system, x, f"no fixed point found from {x0}: F or its "
                                    f"Jacobian is not finite at {x}.", "non_finite")
    xs = max(1.0, float(np.abs(x).max()))
    if sol.success and residual < 1e-8 * xs:
        status, ok, msg = "converged", True, sol.message
    elif residual <= (rounding := _ROUNDING * max(1.0, float(np.abs(J).max()) * xs)):
        status, ok = "converged", True
        msg = (f"converged: |F| = {residual:.3g} is at rounding level for the scale of F "
               f"({rounding:.3g}); the root finder said: {' '.join(sol.message.split())}")
    else:
        status = "max_iter" if getattr(sol, "status", None) == 2 else "stagnated"
        ok = False
        said = (" ".join(sol.message.split()) if not sol.success else
                "the root finder's step test passed, the residual test did not.")
        msg = (f"no fixed point found from {x0}: {said} (|F| = {residual:.3g} stays above "
               "the tolerance: no fixed point near the guess, or a non-zero local minimum "
               "of |F|).")
    return _make_fixed_point(system, x, t, ok, msg, status, J)


def _unknown_fixed_point(system, x, message, status):
    n = system.n_states
    return FixedPoint(x=np.asarray(x, float), jacobian=np.full((n, n), np.nan),
                      eigenvalues=np.full(n, np.nan, complex),
                      eigenvectors=np.full((n, n), np.nan, complex), kind="unknown",
                      stable=False, hyperbolic=False, success=False, message=message,
                      system=system, status=status)


def find_fixed_points(system, guesses, t=0.0, decimals=8):
    """Fixed points reached from several guesses, de-duplicated, sorted by first state.

    Only converged points are returned.
    """
    guesses = check_array("guesses", guesses, ndim=2)
    found = {}
    for g in guesses:
        fp = find_fixed_point(system, g, t)
        if fp.success:
            key = tuple(np.round(fp.x, decimals) + 0.0)
            found.setdefault(key, fp)
    return [found[k] for k in sorted(found)]


def linear_flow(A, name="LinearFlow"):
    """The linear system x' = A x as a :class:`System` (its Jacobian is A).

    Examples
    --------
    >>> sys = linear_flow([[0, 1], [-1, 0]])
    >>> find_fixed_point(sys, [0.1, 0.1]).kind
    'centre'
    """
    A = check_array("A", A, ndim=2)
    if A.shape[0] != A.shape[1]:
        raise ValueError(f"`A` must be square, got shape {A.shape}.")
    n = A.shape[0]
    states = ("x", "y") if n == 2 else tuple(f"x{i + 1}" for i in range(n))

    def rule(t, x, p):
        return np.tensordot(A, x, axes=1)

    return System(rule, states, jacobian=lambda t, x, p: A.copy(), name=name)


#: A planar linear example of every fixed-point type of lecture 1.3 (matrix A of x' = A x).
FIXED_POINT_GALLERY = {
    "stable node": [[-2.0, 0.0], [0.0, -0.5]],
    "stable focus": [[-0.3, 1.0], [-1.0, -0.3]],
    "unstable node": [[1.5, 0.0], [0.0, 0.5]],
    "unstable focus": [[0.3, 1.0], [-1.0, 0.3]],
    "saddle": [[1.0, 0.0], [0.0, -1.0]],
    "centre": [[0.0, 1.0], [-1.0, 0.0]],
    "marginally stable": [[0.0, 0.0], [0.0, -1.0]],
}
