r"""Bifurcation of fixed points (lecture 24 · 4.2): normal forms, eigenvalue paths, fold curves.

* **Normal forms** of the codimension-one bifurcations of equilibria as small
  :class:`~nvlib.systems.Model` subclasses with closed-form branches and diagrams:
  saddle-node :math:`\dot x = \mu - x^2`, transcritical :math:`\dot x = \mu x - x^2`,
  pitchfork :math:`\dot x = \mu x + c x^3` (:math:`c = -1` supercritical, :math:`+1`
  subcritical), imperfect pitchfork :math:`\dot x = h + \mu x - x^3` and Hopf
  :math:`\dot r = \mu r + \ell r^3`, :math:`\dot\theta = \omega` (written in
  :math:`x, y`); :func:`bifurcation_normal_form` builds one by name.
* :func:`eigenvalue_path`: the Jacobian eigenvalues along an equilibrium branch, with
  the parameter values where they cross the imaginary axis and the crossing speed
  :math:`d\,\mathrm{Re}\,\lambda/d\mu` (transversality).
* :func:`continue_folds`: two-parameter continuation of a fold (saddle-node) by
  :func:`~nvlib.continuation.continuation` of the minimally augmented system, with
  detection of cusp points.
* :class:`DuffingSlowFlow`: the first-order multiple-scales slow flow of the forced
  Duffing oscillator near primary resonance, whose folds are the jump points.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ._validation import check_int, check_array, check_real, check_sign
from .continuation import SpecialPoint, continuation, continue_equilibria
from .equilibria import find_fixed_point
from .results import ResponseCurve, Result
from ._tracking import follow_equilibria
from .systems import Model, Param, System

__all__ = ["SaddleNode", "Transcritical", "Pitchfork", "ImperfectPitchfork", "Hopf",
           "DuffingSlowFlow", "DuffingResponse", "bifurcation_normal_form", "NORMAL_FORMS", "ClosedFormBranch",
           "BifurcationDiagram", "eigenvalue_path", "EigenvaluePath", "EigenvalueCrossing",
           "continue_folds", "FoldCurve", "CuspPoint"]

_EPS3 = np.finfo(float).eps ** (1 / 3)


# ---------------------------------------------------------------------------------------
# Closed-form diagrams
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class ClosedFormBranch:
    """One closed-form branch of a normal form.

    Attributes
    ----------
    name : str
        e.g. ``"x = +sqrt(mu)"`` or ``"limit cycle"``.
    mu : ndarray, shape (N,)
    x : ndarray, shape (N,)
        The state (for Hopf: the amplitude r); NaN where the branch does not exist.
    stable : ndarray of bool, shape (N,)
    eigenvalue : ndarray, shape (N,)
        Eigenvalue of the 1-D flow (for Hopf: the radial eigenvalue) on the branch.
    """

    name: str
    mu: np.ndarray
    x: np.ndarray
    stable: np.ndarray
    eigenvalue: np.ndarray

    def __repr__(self):
        ok = np.isfinite(self.x)
        rng = f"mu in [{self.mu[ok].min():.4g}, {self.mu[ok].max():.4g}]" if ok.any() else "empty"
        return f"ClosedFormBranch({self.name!r}, {rng})"

    def plot(self, ax=None, **kwargs):
        """Draw the branch (stable solid, unstable dashed); returns the lines."""
        from .plotting import plot_branch
        ok = np.isfinite(self.x)
        return plot_branch(np.where(ok, self.mu, np.nan), self.x, self.stable, ax=ax,
                           **kwargs)


def _branch(name, mu, x, lam):
    x = np.asarray(x, dtype=float)
    lam = np.where(np.isfinite(x), lam, np.nan)
    return ClosedFormBranch(name=name, mu=mu, x=x, stable=np.asarray(lam < 0) & np.isfinite(x),
                            eigenvalue=lam)


@dataclass(frozen=True, repr=False)
class BifurcationDiagram(Result):
    """Closed-form bifurcation diagram of a normal form (:meth:`_NormalForm.diagram`).

    Attributes
    ----------
    kind : str
    mu : ndarray
    branches : list of ClosedFormBranch
    critical_points : list of dict
        ``kind`` (``"fold"``, ``"branch point"``, ``"hopf"``), ``mu``, ``x``.
    success, status, message :
    """

    kind: str
    mu: np.ndarray
    branches: list
    critical_points: list
    success: bool = True
    status: str = "closed form"
    message: str = "branches in closed form"

    def __repr__(self):
        cps = ", ".join(f"{c['kind']} at mu={c['mu']:.6g}" for c in self.critical_points)
        return f"BifurcationDiagram({self.kind}, {len(self.branches)} branches, [{cps}])"

    def plot(self, ax=None, color="k", annotate=True):
        """Stable branches solid, unstable dashed (:func:`~nvlib.plotting.plot_branch`)."""
        from .plotting import get_ax
        ax = get_ax(ax)
        artists = []
        for br in self.branches:
            if np.isfinite(br.x).sum() >= 2:
                artists += br.plot(ax=ax, color=color)
        if annotate:
            for c in self.critical_points:
                artists += ax.plot([c["mu"]], [c["x"]], "o", color=color,
                                   markerfacecolor="white", zorder=5)
                artists.append(ax.annotate(c["kind"], (c["mu"], c["x"]), xytext=(6, 6),
                                           textcoords="offset points", fontsize=8))
        ax.set_xlabel("μ")
        ax.set_ylabel("r" if self.kind.endswith("hopf") else "x")
        ax.set_title(self.kind)
        return artists


class _NormalForm(Model):
    """Base of the normal-form models: closed-form ``branches`` and ``diagram``."""

    kind = ""

    def branches(self, mu):
        """Closed-form branches at the parameter values ``mu`` (other parameters as set).

        Returns
        -------
        list of ClosedFormBranch
        """
        mu = check_array("mu", mu, ndim=(0, 1))
        with np.errstate(invalid="ignore", divide="ignore"):
            return self._closed_form(np.atleast_1d(mu))

    def critical_points(self):
        """The bifurcation point(s): list of dicts with ``kind``, ``mu``, ``x``."""
        return [dict(kind="fold" if self.kind == "saddle-node" else "branch point",
                     mu=0.0, x=0.0)]

    def diagram(self, mu_range, n=401):
        """Closed-form bifurcation diagram over ``mu_range = (low, high)``.

        Returns
        -------
        BifurcationDiagram
        """
        rng = check_array("mu_range", mu_range, shape=(2,))
        if not rng[0] < rng[1]:
            raise ValueError(f"`mu_range` must be (low, high) with low < high, got {mu_range}.")
        n = check_int("n", n, 3, 1e6)
        mu = np.linspace(rng[0], rng[1], n)
        cps = [c for c in self.critical_points() if rng[0] <= c["mu"] <= rng[1]]
        return BifurcationDiagram(kind=self.kind, mu=mu, branches=self.branches(mu),
                                  critical_points=cps)


class SaddleNode(_NormalForm):
    r"""Saddle-node (fold) normal form :math:`\dot x = \mu - x^2`.

    Branches :math:`x = \pm\sqrt\mu` for :math:`\mu \ge 0`, eigenvalue :math:`-2x`: the upper
    one stable, the lower one unstable; they meet at the fold :math:`\mu = 0`.

    Examples
    --------
    >>> [b.name for b in SaddleNode().branches([1.0])]
    ['x = +sqrt(mu)', 'x = -sqrt(mu)']
    """

    kind = "saddle-node"
    states = ("x",)
    parameters = (Param("mu", 0.0, doc="bifurcation parameter"),)

    @staticmethod
    def rule(t, x, p):
        (x,) = x
        return (p.mu - x * x,)

    @staticmethod
    def jacobian_rule(t, x, p):
        return ((-2.0 * x[0],),)

    def _closed_form(self, mu):
        r = np.where(mu >= 0, np.sqrt(np.abs(mu)), np.nan)
        return [_branch("x = +sqrt(mu)", mu, r, -2 * r), _branch("x = -sqrt(mu)", mu, -r, 2 * r)]


class Transcritical(_NormalForm):
    r"""Transcritical normal form :math:`\dot x = \mu x - x^2`.

    Branches :math:`x = 0` (eigenvalue :math:`\mu`) and :math:`x = \mu` (eigenvalue
    :math:`-\mu`) exchange stability at :math:`\mu = 0`.
    """

    kind = "transcritical"
    states = ("x",)
    parameters = (Param("mu", 0.0, doc="bifurcation parameter"),)

    @staticmethod
    def rule(t, x, p):
        (x,) = x
        return (p.mu * x - x * x,)

    @staticmethod
    def jacobian_rule(t, x, p):
        return ((p.mu - 2.0 * x[0],),)

    def _closed_form(self, mu):
        return [_branch("x = 0", mu, np.zeros_like(mu), mu), _branch("x = mu", mu, mu, -mu)]


class Pitchfork(_NormalForm):
    r"""Pitchfork normal form :math:`\dot x = \mu x + c x^3`, :math:`c \ne 0`.

    :math:`c = -1` (default): supercritical, :math:`x = \pm\sqrt{\mu}` stable for
    :math:`\mu > 0`; :math:`c = +1`: subcritical, :math:`x = \pm\sqrt{-\mu}` unstable for
    :math:`\mu < 0`.  The trivial branch has eigenvalue :math:`\mu`, the others
    :math:`\mu + 3cx^2 = -2\mu`.
    """

    states = ("x",)
    parameters = (Param("mu", 0.0, doc="bifurcation parameter"),
                  Param("c", -1.0, doc="cubic coefficient (< 0 supercritical, > 0 subcritical)"))

    @property
    def kind(self):
        return ("supercritical" if self.p.c < 0 else "subcritical") + " pitchfork"

    def _check_consistency(self, values):
        if values["c"] == 0:
            raise ValueError("`c` must be non-zero (c < 0 supercritical, c > 0 subcritical).")

    @staticmethod
    def rule(t, x, p):
        (x,) = x
        return (p.mu * x + p.c * x * x * x,)

    @staticmethod
    def jacobian_rule(t, x, p):
        return ((p.mu + 3.0 * p.c * x[0] ** 2,),)

    def _closed_form(self, mu):
        c = self.p.c
        r = np.sqrt(-mu / c)
        r = np.where(-mu / c >= 0, r, np.nan)
        return [_branch("x = 0", mu, np.zeros_like(mu), mu),
                _branch("x = +sqrt(-mu/c)", mu, r, -2 * mu),
                _branch("x = -sqrt(-mu/c)", mu, -r, -2 * mu)]


class ImperfectPitchfork(_NormalForm):
    r"""Imperfect pitchfork :math:`\dot x = h + \mu x - x^3`.

    The equilibria are the real roots of :math:`x^3 - \mu x - h = 0` (Cardano, or the
    trigonometric form for three real roots), eigenvalue :math:`\mu - 3x^2`.  For
    :math:`h \ne 0` the pitchfork unfolds into one continuous branch and a fold pair at
    :math:`\mu_f = 3(|h|/2)^{2/3}`, :math:`x_f = -\operatorname{sign}(h)\sqrt{\mu_f/3}`; the
    fold curve in the :math:`(h, \mu)` plane is :math:`27h^2 = 4\mu^3`, with the cusp at
    the origin.
    """

    kind = "imperfect pitchfork"
    states = ("x",)
    parameters = (Param("mu", 0.0, doc="bifurcation parameter"),
                  Param("h", 0.1, doc="imperfection"))

    @staticmethod
    def rule(t, x, p):
        (x,) = x
        return (p.h + p.mu * x - x * x * x,)

    @staticmethod
    def jacobian_rule(t, x, p):
        return ((p.mu - 3.0 * x[0] ** 2,),)

    def critical_points(self):
        h = self.p.h
        if h == 0:
            return [dict(kind="branch point", mu=0.0, x=0.0)]
        mu_f = 3 * (abs(h) / 2) ** (2 / 3)
        return [dict(kind="fold", mu=mu_f, x=-math.copysign(math.sqrt(mu_f / 3), h))]

    def _closed_form(self, mu):
        h = self.p.h
        p, q = -mu, -h                                  # x^3 + p x + q = 0
        disc = 4 * p ** 3 + 27 * q ** 2
        three = disc < 0
        roots = np.full((3, mu.size), np.nan)
        # three real roots: trigonometric form, sorted descending
        pm = np.where(three, p, -1.0)
        m = 2 * np.sqrt(-pm / 3)
        arg = np.clip((3 * q / (2 * pm)) * np.sqrt(-3 / pm), -1.0, 1.0)
        th = np.arccos(arg) / 3
        for k in range(3):
            roots[k] = np.where(three, m * np.cos(th - 2 * np.pi * k / 3), np.nan)
        roots = -np.sort(-roots, axis=0)
        # one real root: Cardano
        D = np.where(three, 0.0, q ** 2 / 4 + p ** 3 / 27)
        one = np.cbrt(-q / 2 + np.sqrt(D)) + np.cbrt(-q / 2 - np.sqrt(D))
        upper, middle, lower = roots
        if h >= 0:      # the continuous branch is the upper one
            upper = np.where(three, upper, one)
        else:
            lower = np.where(three, lower, one)
        lam = lambda x: mu - 3 * x ** 2          # noqa: E731
        return [_branch("upper", mu, upper, lam(upper)), _branch("middle", mu, middle,
                                                                  lam(middle)),
                _branch("lower", mu, lower, lam(lower))]


class Hopf(_NormalForm):
    r"""Hopf normal form, cartesian: with :math:`r^2 = x^2 + y^2`,

    .. math::

        \dot x = \mu x - \omega y + \ell x r^2, \qquad
        \dot y = \omega x + \mu y + \ell y r^2,

    i.e. :math:`\dot r = \mu r + \ell r^3`, :math:`\dot\theta = \omega`.  The origin has the
    eigenvalues :math:`\mu \pm i\omega` (crossing speed :math:`d\,\mathrm{Re}\lambda/d\mu = 1`);
    the limit cycle :math:`r = \sqrt{-\mu/\ell}` exists for :math:`\mu\ell < 0`, stable for
    :math:`\ell < 0` (supercritical), unstable for :math:`\ell > 0` (subcritical).  ``l1``
    is :math:`\ell` (rad/s per unit amplitude squared), ``omega`` in rad/s.
    """

    states = ("x", "y")
    parameters = (Param("mu", 0.0, unit="1/s", doc="bifurcation parameter"),
                  Param("omega", 1.0, low=0.0, low_open=True, unit="rad/s",
                        doc="frequency at the Hopf point"),
                  Param("l1", -1.0, doc="cubic radial coefficient (< 0 supercritical)"))

    @property
    def kind(self):
        return ("supercritical" if self.p.l1 < 0 else "subcritical") + " hopf"

    def _check_consistency(self, values):
        if values["l1"] == 0:
            raise ValueError("`l1` must be non-zero (l1 < 0 supercritical, > 0 subcritical).")

    @staticmethod
    def rule(t, x, p):
        x, y = x
        r2 = x * x + y * y
        return (p.mu * x - p.omega * y + p.l1 * x * r2, p.omega * x + p.mu * y + p.l1 * y * r2)

    @staticmethod
    def jacobian_rule(t, x, p):
        x, y = x
        r2 = x * x + y * y
        return ((p.mu + p.l1 * (r2 + 2 * x * x), -p.omega + 2 * p.l1 * x * y),
                (p.omega + 2 * p.l1 * x * y, p.mu + p.l1 * (r2 + 2 * y * y)))

    def critical_points(self):
        return [dict(kind="hopf", mu=0.0, x=0.0)]

    def _closed_form(self, mu):
        ell = self.p.l1
        r = np.where(-mu / ell >= 0, np.sqrt(np.abs(mu / ell)), np.nan)
        return [_branch("equilibrium r = 0", mu, np.zeros_like(mu), mu),
                _branch("limit cycle", mu, r, -2 * mu)]


#: Names accepted by :func:`bifurcation_normal_form` and the model they build.
NORMAL_FORMS = {
    "saddle-node": (SaddleNode, {}),
    "transcritical": (Transcritical, {}),
    "supercritical pitchfork": (Pitchfork, {"c": -1.0}),
    "subcritical pitchfork": (Pitchfork, {"c": 1.0}),
    "imperfect pitchfork": (ImperfectPitchfork, {}),
    "supercritical hopf": (Hopf, {"l1": -1.0}),
    "subcritical hopf": (Hopf, {"l1": 1.0}),
}


def bifurcation_normal_form(kind, **params):
    """The normal-form model of a bifurcation by name.

    Parameters
    ----------
    kind : str
        One of :data:`NORMAL_FORMS`: ``"saddle-node"``, ``"transcritical"``,
        ``"supercritical pitchfork"``, ``"subcritical pitchfork"``, ``"imperfect pitchfork"``,
        ``"supercritical hopf"``, ``"subcritical hopf"``.
    **params
        Parameter values (``mu``, and ``h``, ``omega``, ``l1`` where they exist).

    Examples
    --------
    >>> bifurcation_normal_form("subcritical pitchfork", mu=-1.0).kind
    'subcritical pitchfork'
    """
    if kind not in NORMAL_FORMS:
        raise ValueError(f"Unknown `kind` {kind!r}; allowed: {tuple(NORMAL_FORMS)}.")
    cls, fixed = NORMAL_FORMS[kind]
    clash = set(fixed) & set(params)
    if clash:
        raise ValueError(f"{kind!r} fixes {sorted(clash)}; do not pass them.")
    return cls(**fixed, **params)


class DuffingSlowFlow(Model):
    r"""Slow flow of the forced Duffing oscillator near primary resonance (first-order MMS).

    For :math:`\ddot u + 2\mu\dot u + u + \alpha u^3 = f\cos\Omega t`, :math:`\Omega = 1 +
    \sigma` (small :math:`\mu, \alpha, f, \sigma`), :math:`u \approx a\cos(\Omega t -
    \gamma)` with :math:`a' = -\mu a + \tfrac f2\sin\gamma`, :math:`a\gamma' = \sigma a -
    \tfrac{3\alpha}8 a^3 + \tfrac f2\cos\gamma`.  In cartesian coordinates
    :math:`p = a\cos\gamma`, :math:`q = a\sin\gamma`, with :math:`\nu = \sigma -
    \tfrac{3\alpha}{8}(p^2 + q^2)`:

    .. math::

        p' = -\mu p - \nu q, \qquad q' = \nu p - \mu q + \tfrac f2 .

    Equilibria satisfy :math:`a^2\left[(\sigma - \tfrac38\alpha a^2)^2 + \mu^2\right] =
    f^2/4`; the trace of the Jacobian is :math:`-2\mu` and its determinant
    :math:`\mu^2 + (\sigma - \tfrac38\alpha a^2)(\sigma - \tfrac98\alpha a^2)`, whose zeros
    are the folds (jump points) of the response curve.
    """

    states = ("p", "q")
    parameters = (Param("mu", 0.1, low=0.0, doc="damping (half the damping coefficient)"),
                  Param("alpha", 1.0, doc="cubic stiffness"),
                  Param("sigma", 0.0, doc="detuning, Omega = 1 + sigma"),
                  Param("f", 0.1, doc="forcing amplitude"))

    @staticmethod
    def rule(t, x, p):
        u, v = x
        nu = p.sigma - 0.375 * p.alpha * (u * u + v * v)
        return (-p.mu * u - nu * v, nu * u - p.mu * v + 0.5 * p.f)

    @staticmethod
    def jacobian_rule(t, x, p):
        u, v = x
        k = 0.75 * p.alpha
        nu = p.sigma - 0.375 * p.alpha * (u * u + v * v)
        return ((-p.mu + k * u * v, -nu + k * v * v), (nu - k * u * u, -p.mu - k * u * v))

    # -- closed forms of the response curve, its folds and the cusp -----------------------
    def _check_closed_form(self, need_mu=True):
        if self.p.alpha == 0:
            raise ValueError("`alpha` must be non-zero: the linear response has no folds.")
        if need_mu and self.p.mu <= 0:
            raise ValueError(f"`mu` must be > 0 for a bounded response curve, got {self.p.mu}.")

    def response_curve(self, sigma_range=(-1.0, 1.0), n_points=400):
        r"""Closed-form frequency response :math:`a(\sigma)` at the current ``mu, alpha, f``.

        With :math:`\kappa = 3\alpha/8` and the peak :math:`a_{pk} = f/(2\mu)`, the
        equilibria are, for :math:`\phi \in (0, \pi)`,

        .. math::

            a = a_{pk}\sin\phi, \qquad \sigma = \kappa a^2 - \mu\cot\phi ,

        one curve in branch order (the branch below the backbone for :math:`\phi <
        \pi/2`); stable where :math:`\det\mathbf J = \mu^2 + (\sigma - \kappa a^2)
        (\sigma - 3\kappa a^2) > 0` (the trace is :math:`-2\mu`).  The jump points are
        the real roots of the discriminant of the response cubic in :math:`z = a^2`, a
        quartic in :math:`\sigma` (:meth:`jump_points`).

        Parameters
        ----------
        sigma_range : (float, float)
            Detuning window the curve must span (it is traced beyond it on both sides).
        n_points : int
            Number of points (>= 10).

        Returns
        -------
        DuffingResponse

        Examples
        --------
        >>> rc = DuffingSlowFlow(mu=0.1, alpha=1.0, f=0.3).response_curve((-0.5, 2.0))
        >>> round(rc.peak[1], 12), len(rc.special('fold'))
        (1.5, 2)
        """
        self._check_closed_form()
        rng = check_array("sigma_range", sigma_range, shape=(2,))
        n = check_int("n_points", n_points, 10, 1e7)
        mu, kap, f = self.p.mu, 0.375 * self.p.alpha, self.p.f
        a_pk = f / (2 * mu)
        span = float(np.max(np.abs(rng))) + abs(kap) * a_pk ** 2 + mu
        phi_min = math.atan(mu / span)
        phi = np.linspace(phi_min, math.pi - phi_min, n)
        a = a_pk * np.sin(phi)
        sigma = kap * a ** 2 - mu / np.tan(phi)
        det = mu ** 2 + (sigma - kap * a ** 2) * (sigma - 3 * kap * a ** 2)
        folds = []
        for j in self.jump_points():
            i = int(np.argmin(np.hypot(sigma - j["sigma"], a - j["a"])))
            folds.append((j, i))
        out = DuffingResponse(sigma=sigma, a=a, stable=det > 0, det=det,
                              backbone_peak=(kap * a_pk ** 2, a_pk), special_points=(),
                              mu=mu, alpha=self.p.alpha, f=f)
        sps = tuple(SpecialPoint(kind="fold", index=i, u=out.equilibrium(j["sigma"], j["a"]),
                                 lam=float(j["sigma"]), amplitude=float(j["a"]))
                    for j, i in folds)
        return replace(out, special_points=sps)

    def _fold_branch(self, sign, z):
        """sigma and f on the fold locus, branch ``sign`` of sigma = 2 kappa z +- sqrt(...)."""
        mu, kap = self.p.mu, 0.375 * self.p.alpha
        z = np.asarray(z, dtype=float)
        s = 2 * kap * z + sign * np.sqrt(np.maximum(kap ** 2 * z ** 2 - mu ** 2, 0.0))
        return s, 2 * np.sqrt(z * ((s - kap * z) ** 2 + mu ** 2))

    def _solve_fold(self, sign, f, lo, hi=None):
        """z in [lo, hi] on branch ``sign`` where the fold forcing equals f (monotonic there)."""
        from scipy.optimize import brentq
        g = lambda zz: float(self._fold_branch(sign, zz)[1]) - f        # noqa: E731
        if hi is None:
            hi = 2 * lo + 1e-12
            while g(hi) < 0:
                hi *= 2
        if g(lo) * g(hi) > 0:
            return None
        return brentq(g, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps)

    def jump_points(self):
        r"""The folds (jump points) of the response curve in :math:`\sigma`, closed form.

        A fold is a double root of the response cubic in :math:`z = a^2`: :math:`G = 0` and
        :math:`G_z = \det\mathbf J = 0`.  The second gives :math:`\sigma = 2\kappa z \pm
        \sqrt{\kappa^2z^2 - \mu^2}` and the first then :math:`f^2 = 4z[(\sigma - \kappa
        z)^2 + \mu^2]` (:meth:`fold_curve`).  Along the branch through the cusp,
        :math:`f` falls from :math:`z_0 = \mu/\lvert\kappa\rvert` to the cusp's
        :math:`z_c` and rises beyond it, and along the other branch it rises from
        :math:`z_0`; so each fold is the root of a monotonic equation in :math:`z`, solved
        by Brent's method (well conditioned up to the cusp, where the two folds merge).
        Equivalently the folds are the real roots of the discriminant of :math:`G`, a
        quartic in :math:`\sigma`, but those become a near-double root at the cusp.

        Returns
        -------
        list of dict
            ``sigma`` and ``a`` of each fold, by increasing ``sigma``; empty below the cusp,
            the cusp itself once at :math:`f = f_c`.
        """
        self._check_closed_form(need_mu=False)
        cusp = self.cusp()
        f, mu, kap = self.p.f, self.p.mu, 0.375 * self.p.alpha
        if f < cusp["f"]:
            return []
        zc = cusp["a"] ** 2
        if f == cusp["f"]:
            return [dict(sigma=cusp["sigma"], a=cusp["a"])]
        sc = -np.sign(kap)                               # the branch through the cusp
        z0 = mu / abs(kap)
        z_big = self._solve_fold(sc, f, zc)              # ends the resonant branch
        f0 = float(self._fold_branch(sc, z0)[1])
        if f <= f0 and zc > z0:
            z_small, s_small = self._solve_fold(sc, f, z0, zc), sc
        else:
            z_small, s_small = self._solve_fold(-sc, f, z0), -sc
        out = []
        for sign, zz in ((sc, z_big), (s_small, z_small)):
            if zz is not None and zz > 0:
                out.append(dict(sigma=float(self._fold_branch(sign, zz)[0]), a=math.sqrt(zz)))
        return sorted(out, key=lambda j: j["sigma"])

    def cusp(self):
        r"""The cusp of the jump points in the :math:`(\sigma, f)` plane, closed form.

        The two folds are born together where the response cubic in :math:`z = a^2` has a
        triple root (:math:`G = G_z = G_{zz} = 0`):

        .. math::

            \sigma_c = \sqrt3\,\mu\operatorname{sign}\alpha, \qquad
            f_c^2 = \frac{256\,\mu^3}{9\sqrt3\,\lvert\alpha\rvert}, \qquad
            a_c^2 = \frac{16\,\sigma_c}{9\alpha} .

        Returns
        -------
        dict
            ``sigma``, ``f``, ``a``.
        """
        self._check_closed_form(need_mu=False)
        mu, al = self.p.mu, self.p.alpha
        s_c = math.copysign(math.sqrt(3.0) * mu, al)
        return dict(sigma=s_c, f=math.sqrt(256 * mu ** 3 / (9 * math.sqrt(3.0) * abs(al))),
                    a=math.sqrt(16 * s_c / (9 * al)))

    def fold_curve(self, f_max, n_points=400):
        r"""The fold curve in the :math:`(\sigma, f)` plane at the current ``mu, alpha``.

        A fold satisfies the response relation and :math:`\det\mathbf J = 0`, so on it,
        with :math:`z = a^2 \ge \mu/\lvert\kappa\rvert`,

        .. math::

            \sigma = 2\kappa z \pm \sqrt{\kappa^2z^2 - \mu^2}, \qquad
            f^2 = 4z\left[(\sigma - \kappa z)^2 + \mu^2\right] .

        The two signs join at :math:`z = \mu/\lvert\kappa\rvert`; the curve is returned in
        one piece, in curve order: from ``f_max`` down along the folds that end the resonant
        (upper) branch, through the cusp, and up along the folds that end the lower branch,
        to ``f_max`` again.

        Parameters
        ----------
        f_max : float
            Largest forcing on the curve (> the cusp's :math:`f_c`).
        n_points : int

        Returns
        -------
        FoldCurve
            ``params = ("sigma", "f")``, ``status="closed form"``, the cusp of :meth:`cusp`;
            ``quadratic_coefficient`` is not evaluated (NaN).
        """
        self._check_closed_form(need_mu=False)
        cusp = self.cusp()
        f_max = check_real("f_max", f_max, cusp["f"], low_open=True)
        n = check_int("n_points", n_points, 10, 1e7)
        mu, kap = self.p.mu, 0.375 * self.p.alpha
        z0 = mu / abs(kap)

        branch = self._fold_branch

        # z at f = f_max on each branch: f grows without bound, bracket and bisect
        from scipy.optimize import brentq
        ends = []
        for sign in (-np.sign(kap), np.sign(kap)):
            lo = cusp["a"] ** 2 if sign == -np.sign(kap) else z0
            hi = 2 * lo
            while branch(sign, hi)[1] < f_max:
                hi *= 2
            ends.append(brentq(lambda zz: branch(sign, zz)[1] - f_max, lo, hi, xtol=1e-14))
        m = n // 2
        zc_side = np.geomspace(ends[0], z0, m)        # jump-up side, through the cusp
        other = np.geomspace(z0, ends[1], n - m + 1)[1:]
        s1, f1 = branch(-np.sign(kap), zc_side)
        s2, f2 = branch(np.sign(kap), other)
        sig, ff = np.concatenate([s1, s2]), np.concatenate([f1, f2])
        z = np.concatenate([zc_side, other])
        nu = sig - kap * z
        den = mu ** 2 + nu ** 2
        X = np.vstack([-nu * ff / (2 * den), mu * ff / (2 * den)])
        k = int(np.argmin(ff[:m]))
        c_pt = CuspPoint(x=np.array([-(cusp["sigma"] - kap * cusp["a"] ** 2) * cusp["f"],
                                     mu * cusp["f"]]) / (2 * (mu ** 2 + (cusp["sigma"] - kap
                                                                         * cusp["a"] ** 2) ** 2)),
                         values=np.array([cusp["sigma"], cusp["f"]]), index=min(k, z.size - 2),
                         refined=True)
        return FoldCurve(params=("sigma", "f"), x=X, values=np.vstack([sig, ff]),
                         quadratic_coefficient=np.full(z.size, np.nan), cusps=[c_pt],
                         turning_points=[], start={}, branches=(), success=True,
                         status="closed form", message="fold curve in closed form")


@dataclass(frozen=True, repr=False)
class DuffingResponse(ResponseCurve):
    r"""Closed-form response curve of :class:`DuffingSlowFlow` (:meth:`~DuffingSlowFlow.response_curve`).

    A :class:`~nvlib.results.ResponseCurve` in the detuning (``param = "sigma"``):
    ``values`` is :math:`\sigma`, ``amplitude`` is :math:`a`, the folds are its
    ``special_points`` and ``state_at(sigma)`` gives the slow-flow equilibria
    :math:`(p, q)` on each branch.

    Attributes
    ----------
    sigma, a : ndarray, shape (N,)
        Detuning and amplitude, in branch order (round the peak).
    stable : ndarray of bool
    det : ndarray
        :math:`\det\mathbf J` of the slow flow (the trace is :math:`-2\mu`).
    backbone_peak : (float, float)
        ``(sigma, a)`` of the exact peak, on the backbone (``peak`` returns it).
    special_points : tuple of SpecialPoint
        The folds (kind ``"fold"``, ``value`` = sigma, ``amplitude`` = a, ``u`` = (p, q)),
        by increasing sigma.
    mu, alpha, f : float
        The slow flow's parameters.
    """

    sigma: np.ndarray
    a: np.ndarray
    stable: np.ndarray
    det: np.ndarray
    backbone_peak: tuple
    special_points: tuple
    mu: float
    alpha: float
    f: float
    param = "sigma"

    @property
    def values(self):
        return self.sigma

    @property
    def amplitude(self):
        return self.a

    @property
    def peak(self):
        """``(sigma, a)`` of the peak, exact (on the backbone sigma = 3 alpha a^2 / 8)."""
        return self.backbone_peak

    def equilibrium(self, sigma, a):
        """The slow-flow equilibrium (p, q) with amplitude ``a`` at detuning ``sigma``."""
        nu = sigma - 0.375 * self.alpha * a ** 2
        d = 2 * (self.mu ** 2 + nu ** 2)
        return np.array([-nu * self.f / d, self.mu * self.f / d])

    def _state(self, i, s, value):
        # the exact equilibrium: the root z = a^2 of the response cubic
        # z [(sigma - kappa z)^2 + mu^2] = f^2/4 nearest to the interpolated amplitude
        a = float(self.a[i] + s * (self.a[i + 1] - self.a[i]))
        kap, sig = 0.375 * self.alpha, float(value)
        z = np.roots([kap ** 2, -2 * sig * kap, sig ** 2 + self.mu ** 2, -0.25 * self.f ** 2])
        z = z.real[(np.abs(z.imag) < 1e-9 * (1 + np.abs(z.real))) & (z.real > 0)]
        if z.size:
            a = float(np.sqrt(z[np.argmin(np.abs(z - a * a))]))
        return self.equilibrium(sig, a)

    def __repr__(self):
        j = ", ".join(f"{sp.value:.6g}" for sp in self.special_points)
        return (f"DuffingResponse(peak a={self.peak[1]:.6g} at sigma={self.peak[0]:.6g}, "
                f"folds at [{j}])")

    def plot(self, ax=None, color="k", label=None, annotate=True, **kwargs):
        """Stable solid, unstable dashed, folds as open circles; returns artists."""
        artists = super().plot(ax=ax, color=color, label=label, annotate=annotate, **kwargs)
        ax = artists[0].axes if artists else ax
        if ax is not None:
            ax.set_xlabel("σ")
            ax.set_ylabel("a")
        return artists


# ---------------------------------------------------------------------------------------
# Eigenvalue paths
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class EigenvalueCrossing:
    """An eigenvalue (or complex pair) crossing the imaginary axis along a path.

    Attributes
    ----------
    kind : str
        ``"real"`` (a real eigenvalue through 0: fold or branch point) or
        ``"complex pair"`` (Hopf).
    value : float
        Parameter value of the crossing.
    x : ndarray
        The equilibrium there.
    eigenvalue : complex
        The crossing eigenvalue (for a pair the one with Im > 0: its imaginary part is the
        frequency in rad/s).
    speed : float
        :math:`d\\,\\mathrm{Re}\\lambda/d(\\text{param})` at the crossing (central difference
        of re-solved equilibria); NaN at a fold, where λ ∝ ±√(μ − μc).
    """

    kind: str
    value: float
    x: np.ndarray
    eigenvalue: complex
    speed: float

    def __repr__(self):
        return (f"EigenvalueCrossing({self.kind!r}, value={self.value:.8g}, "
                f"eigenvalue={self.eigenvalue:.6g}, speed={self.speed:.6g})")


@dataclass(frozen=True, repr=False)
class EigenvaluePath(Result):
    """Result of :func:`eigenvalue_path`.

    Attributes
    ----------
    param : str
    values : ndarray, shape (N,)
        Parameter values (for ``follow="arclength"``: those of the branch points).
    x : ndarray, shape (n_states, N)
    eigenvalues : ndarray of complex, shape (n_states, N)
        Row i follows one eigenvalue (matched to the nearest at the previous point).
    crossings : list of EigenvalueCrossing
    branch : Branch or None
        The continuation branch (``follow="arclength"``).
    success, status, message :
    """

    param: str
    values: np.ndarray
    x: np.ndarray
    eigenvalues: np.ndarray
    crossings: list
    success: bool
    status: str
    message: str
    branch: object = None

    def __repr__(self):
        cr = ", ".join(f"{c.kind} at {self.param}={c.value:.6g}" for c in self.crossings)
        return (f"EigenvaluePath({self.values.size} values, crossings=[{cr}], "
                f"status={self.status!r})")

    def plot(self, ax=None):
        """Eigenvalues in the complex plane, one line per eigenvalue, arrows in the direction
        of increasing path index, crossings marked; returns artists."""
        from .plotting import get_ax
        ax = get_ax(ax)
        artists = [ax.axvline(0.0, color="0.5", lw=0.8), ax.axhline(0.0, color="0.85", lw=0.6)]
        for lam in self.eigenvalues:
            ok = np.isfinite(lam)
            lam = lam[ok]
            if lam.size == 0:
                continue
            line = ax.plot(lam.real, lam.imag, "-", lw=1.5)
            artists += line
            if lam.size > 1:
                k = max(1, lam.size // 2)
                artists.append(ax.annotate("", xy=(lam[k].real, lam[k].imag),
                                           xytext=(lam[k - 1].real, lam[k - 1].imag),
                                           arrowprops=dict(arrowstyle="->",
                                                           color=line[0].get_color())))
        for c in self.crossings:
            lam = np.array([c.eigenvalue, np.conj(c.eigenvalue)])
            artists += ax.plot(lam.real, lam.imag, "o", color="k", markerfacecolor="white")
        ax.set_xlabel("Re λ")
        ax.set_ylabel("Im λ")
        ax.set_title(f"eigenvalues along {self.param}")
        return artists


def _track(eigs):
    """Reorder the columns of eigs (N, n) so that each row follows one eigenvalue."""
    from scipy.optimize import linear_sum_assignment
    eigs = np.array(eigs, dtype=complex)
    out = eigs.copy()
    for k in range(1, eigs.shape[0]):
        prev, cur = out[k - 1], eigs[k]
        if not (np.all(np.isfinite(prev)) and np.all(np.isfinite(cur))):
            continue
        _, col = linear_sum_assignment(np.abs(prev[:, None] - cur[None, :]))
        out[k] = cur[col]
    return out.T


def _eigs_at(system, param, lam, x0):
    fp = find_fixed_point(system.with_params(**{param: float(lam)}), x0)
    if not fp.success:
        raise RuntimeError(fp.message)
    return fp.x, np.linalg.eigvals(fp.jacobian)


def _closest(ev, ref):
    return ev[int(np.argmin(np.abs(ev - ref)))]


def _crossing_speed(system, param, lam, x, ref):
    h = 1e-5 * max(1.0, abs(lam))
    try:
        _, ea = _eigs_at(system, param, lam - h, x)
        _, eb = _eigs_at(system, param, lam + h, x)
    except (RuntimeError, ValueError):
        return float("nan")
    return float((_closest(eb, ref).real - _closest(ea, ref).real) / (2 * h))


def eigenvalue_path(system, param, values, x0, *, follow="newton", x0_tol=1e-6, **kw):
    r"""Eigenvalues of the Jacobian along an equilibrium branch, and their crossings.

    Along the branch :math:`\mathbf x^*(\mu)`, :math:`\mathbf f(\mathbf x^*; \mu) = 0`, the
    eigenvalues :math:`\lambda_i(\mu)` of :math:`\mathbf J = \partial\mathbf f/\partial\mathbf x`
    leave the left half plane at a bifurcation: a real one through 0 (static: fold,
    transcritical, pitchfork) or a complex pair through :math:`\pm i\omega` (dynamic: Hopf,
    transversality :math:`d\,\mathrm{Re}\lambda/d\mu \ne 0`).

    Parameters
    ----------
    system : System
        Autonomous.
    param : str
        The parameter.
    values : array_like, shape (N,)
        ``follow="newton"``: the parameter values, in order; the equilibrium is re-solved at
        each by Newton (:func:`~nvlib.find_fixed_point`) from a tangent predictor, and a lost
        branch (a fold) ends the path.  ``follow="arclength"``: only the range
        ``(min(values), max(values))`` and the direction ``values[0] -> values[-1]`` are used;
        the branch is traced by :func:`~nvlib.continue_equilibria` from
        ``system.with_params(param=values[0])``, round folds.
    x0 : array_like, shape (n_states,)
        The equilibrium at ``values[0]`` (residual checked).
    follow : {"newton", "arclength"}
    x0_tol : float
        Allowed relative residual of ``x0``.
    **kw
        Passed to :func:`~nvlib.continue_equilibria` (``follow="arclength"``).

    Returns
    -------
    EigenvaluePath
        Crossings located by Brent's method (Newton) or from the branch's refined special
        points (arclength); the speed by a central difference of re-solved equilibria.

    Raises
    ------
    ValueError
        For an unknown ``param`` or ``follow``, empty or non-finite ``values``, or an
        ``x0`` that is not an equilibrium.

    Examples
    --------
    >>> import numpy as np
    >>> path = eigenvalue_path(Hopf(mu=-1.0), "mu", np.linspace(-1, 1, 21), [0.0, 0.0])
    >>> c = path.crossings[0]
    >>> c.kind, round(c.value, 10), round(c.eigenvalue.imag, 10), round(c.speed, 8)
    ('complex pair', 0.0, 1.0, 1.0)
    """
    if follow not in ("newton", "arclength"):
        raise ValueError(f"`follow` must be 'newton' or 'arclength', got {follow!r}.")
    x0_tol = check_real("x0_tol", x0_tol, 0, low_open=True)
    if follow == "newton":
        values, X, J, status, msg, k_ok = follow_equilibria(system, param, values, x0, x0_tol)
        ev = np.full((values.size, system.n_states), np.nan, dtype=complex)
        for k in range(k_ok):
            ev[k] = np.linalg.eigvals(J[:, :, k])
        branch = None
    else:
        values_in = check_array("values", values, ndim=1)
        if not isinstance(system, System) or param not in system.params:
            raise ValueError(f"Unknown parameter `param` = {param!r}; parameters are "
                             f"{tuple(getattr(system, 'params', {}))}.")
        start = system.with_params(**{param: float(values_in[0])})
        x0 = start.check_state(x0, "x0")
        res = float(np.max(np.abs(start.rhs(0.0, x0))))
        if not res <= x0_tol * (1.0 + float(np.max(np.abs(x0)))):
            raise ValueError(f"`x0` = {x0.tolist()} is not an equilibrium at {param} = "
                             f"{values_in[0]:g}: max |f(x0)| = {res:.3g} > {x0_tol:g}.")
        lo, hi = float(values_in.min()), float(values_in.max())
        if lo == hi:
            raise ValueError("`values` must span a range for follow='arclength'.")
        kw.setdefault("direction", 1 if values_in[-1] >= values_in[0] else -1)
        branch = continue_equilibria(start, param, x0, (lo, hi), **kw)
        values, X = branch.lam, branch.u
        ev = np.asarray(branch.eigenvalues, dtype=complex).reshape(-1, values.size).T
        k_ok = values.size
        status, msg = branch.status, branch.message
    eig = _track(ev)                                         # (n, N)
    crossings = []
    if branch is None:
        from scipy.optimize import brentq
        for i in range(eig.shape[0]):
            for k in range(k_ok - 1):
                la, lb = eig[i, k], eig[i, k + 1]
                if not ((la.real < 0 <= lb.real) or (la.real > 0 >= lb.real)):
                    continue
                pair = abs(la.imag) > 1e-9 * max(1.0, abs(la)) and \
                    abs(lb.imag) > 1e-9 * max(1.0, abs(lb))
                if pair and la.imag < 0:
                    continue                                    # count a pair once
                va, vb = float(values[k]), float(values[k + 1])

                def ref(v):
                    th = (v - va) / (vb - va)
                    return la + th * (lb - la)

                def g(v):
                    _, e = _eigs_at(system, param, v, X[:, k])
                    return _closest(e, ref(v)).real
                try:
                    vc = float(brentq(g, va, vb, xtol=1e-13, rtol=4 * np.finfo(float).eps))
                    xc, e = _eigs_at(system, param, vc, X[:, k])
                    lc = _closest(e, ref(vc))
                except (RuntimeError, ValueError):
                    th = la.real / (la.real - lb.real)
                    vc, xc, lc = va + th * (vb - va), X[:, k] + th * (X[:, k + 1] - X[:, k]), ref(
                        va + th * (vb - va))
                speed = _crossing_speed(system, param, vc, xc, lc)
                crossings.append(EigenvalueCrossing(kind="complex pair" if pair else "real",
                                                    value=vc, x=np.asarray(xc, float),
                                                    eigenvalue=complex(lc), speed=speed))
        crossings.sort(key=lambda c: abs(c.value - values[0]))
    else:
        for sp_ in branch.special_points:
            ev_sp = sp_.eigenvalues
            if ev_sp is None:
                s_ = start.with_params(**{param: sp_.lam})
                ev_sp = np.linalg.eigvals(s_.jacobian(0.0, sp_.u))
            ev_sp = np.asarray(ev_sp, dtype=complex)
            lc = ev_sp[int(np.argmin(np.abs(ev_sp.real)))]
            if sp_.kind == "hopf":
                lc = complex(lc.real, abs(lc.imag))
                speed = _crossing_speed(start, param, sp_.lam, sp_.u, lc)
                kind = "complex pair"
            else:
                kind = "real"
                speed = (float("nan") if sp_.kind == "fold"
                         else _crossing_speed(start, param, sp_.lam, sp_.u, lc))
            crossings.append(EigenvalueCrossing(kind=kind, value=float(sp_.lam),
                                                x=np.asarray(sp_.u, float),
                                                eigenvalue=complex(lc), speed=speed))
    return EigenvaluePath(param=param, values=np.asarray(values, float), x=X, eigenvalues=eig,
                          crossings=crossings, success=status in ("completed",
                                                                   "lam_range reached",
                                                                   "max_steps"),
                          status=status, message=msg, branch=branch)


# ---------------------------------------------------------------------------------------
# Two-parameter continuation of folds
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class CuspPoint:
    """A cusp on a fold curve: the quadratic coefficient of the fold vanishes.

    Attributes
    ----------
    x : ndarray
        Equilibrium at the cusp.
    values : ndarray, shape (2,)
        ``(p1, p2)`` there.
    index : int
        Between fold-curve points ``index`` and ``index + 1``.
    refined : bool
        Solved from the cusp system f = 0, g = 0, a = 0 (Newton); else interpolated.
    """

    x: np.ndarray
    values: np.ndarray
    index: int
    refined: bool

    def __repr__(self):
        return (f"CuspPoint(values=({self.values[0]:.8g}, {self.values[1]:.8g}), "
                f"x={np.round(self.x, 8).tolist()}, refined={self.refined})")


@dataclass(frozen=True, repr=False)
class FoldCurve(Result):
    r"""Result of :func:`continue_folds`.

    Attributes
    ----------
    params : (str, str)
        ``(p1, p2)``.
    x : ndarray, shape (n_states, N)
        Equilibria on the fold curve, in curve order.
    values : ndarray, shape (2, N)
        ``p1`` (row 0) and ``p2`` (row 1) along the curve.
    quadratic_coefficient : ndarray, shape (N,)
        :math:`a = \tfrac12\,\mathbf w^{\mathsf T}\mathbf f_{\mathbf{xx}}[\mathbf v, \mathbf v]
        /(\lVert\mathbf w\rVert\lVert\mathbf v\rVert^2)` with :math:`\mathbf v,\mathbf w` the
        right and left null vectors of :math:`\mathbf J`: the fold's normal-form coefficient
        (:math:`\dot\xi = \beta + a\xi^2`); a sign change is a cusp.
    cusps : list of CuspPoint
    turning_points : list of SpecialPoint
        Points where the curve turns back in ``p2`` (kind ``"turning point"``, located by
        the continuation; ``index`` refers to that continuation's branch).
    start : dict
        The fold from which the curve was continued (``x``, ``p1``, ``p2``).
    branches : tuple of Branch
        The continuations (towards decreasing and increasing ``p2``).
    success, status, message :
    """

    params: tuple
    x: np.ndarray
    values: np.ndarray
    quadratic_coefficient: np.ndarray
    cusps: list
    turning_points: list
    start: dict
    branches: tuple
    success: bool
    status: str
    message: str

    def __repr__(self):
        p1, p2 = self.params
        cs = ", ".join(f"({c.values[0]:.6g}, {c.values[1]:.6g})" for c in self.cusps)
        return (f"FoldCurve(({p1}, {p2}), {self.values.shape[1]} points, cusps=[{cs}], "
                f"status={self.status!r})")

    def plot(self, ax=None, horizontal=None, color="tab:red"):
        """The fold curve in the parameter plane (``horizontal``: the parameter on the x
        axis, default ``p2``) with the cusps marked; returns artists."""
        from .plotting import get_ax
        ax = get_ax(ax)
        p1, p2 = self.params
        horizontal = p2 if horizontal is None else horizontal
        if horizontal not in self.params:
            raise ValueError(f"`horizontal` must be one of {self.params}, got {horizontal!r}.")
        ih = self.params.index(horizontal)
        iv = 1 - ih
        artists = ax.plot(self.values[ih], self.values[iv], "-", color=color, lw=1.5,
                          label="folds")
        for c in self.cusps:
            artists += ax.plot([c.values[ih]], [c.values[iv]], "o", color="k", zorder=5)
            artists.append(ax.annotate("cusp", (c.values[ih], c.values[iv]), xytext=(6, 6),
                                       textcoords="offset points", fontsize=8))
        ax.set_xlabel(self.params[ih])
        ax.set_ylabel(self.params[iv])
        return artists


class _Augmented:
    """f(x; p1, p2) = 0 and the bordered test function g = 0 (minimally augmented system).

    With fixed bordering vectors b, c (left and right singular vectors of J at the start),

        [J  b] [v]   [0]          [J^T c] [w]   [0]
        [c' 0] [g] = [1],         [b'  0] [h] = [1],

    g(x, p) = 0 iff J is singular; then J v = 0 and w' J = 0 (Govaerts 2000, ch. 3)."""

    def __init__(self, system, p1, p2, b, c):
        self.system, self.p1, self.p2, self.b, self.c = system, p1, p2, b, c
        self.n = system.n_states

    def at(self, v1, v2):
        try:
            return self.system.with_params(**{self.p1: float(v1), self.p2: float(v2)})
        except ValueError:
            return None

    def bordered(self, J):
        n = self.n
        M = np.zeros((n + 1, n + 1))
        M[:n, :n], M[:n, n], M[n, :n] = J, self.b, self.c
        rhs = np.zeros(n + 1)
        rhs[n] = 1.0
        z = np.linalg.solve(M, rhs)
        Mt = np.zeros((n + 1, n + 1))
        Mt[:n, :n], Mt[:n, n], Mt[n, :n] = J.T, self.c, self.b
        zt = np.linalg.solve(Mt, rhs)
        return z[:n], z[n], zt[:n]

    def F(self, u, lam):
        n = self.n
        s = self.at(u[n], lam)
        if s is None or not np.all(np.isfinite(u)):
            return np.full(n + 1, np.nan)
        x = u[:n]
        try:
            with np.errstate(all="ignore"):
                _, g, _ = self.bordered(s.jacobian(0.0, x))
                return np.append(s.rhs(0.0, x), g)
        except (np.linalg.LinAlgError, ValueError, ArithmeticError):
            return np.full(n + 1, np.nan)      # undefined here: the continuation says so

    def quadratic(self, x, v1, v2):
        """a = (1/2) w' D^2 f[v, v] / (|w| |v|^2), D^2 f[v, v] = (J(x + hv) - J(x - hv)) v / 2h."""
        s = self.at(v1, v2)
        if s is None:
            return np.nan
        try:
            with np.errstate(all="ignore"):
                v, _, w = self.bordered(s.jacobian(0.0, x))
                vn = v / np.linalg.norm(v)
                h = np.finfo(float).eps ** 0.25 * max(1.0, float(np.max(np.abs(x))))
                d2 = (s.jacobian(0.0, x + h * vn) - s.jacobian(0.0, x - h * vn)) @ vn / (2 * h)
                return 0.5 * float(w @ d2) / np.linalg.norm(w)
        except (np.linalg.LinAlgError, ValueError, ArithmeticError):
            return np.nan


def continue_folds(system, params, x0, p2_range, *, p1_range=(-np.inf, np.inf), direction=1,
                   both=True, x0_tol=1e-6, find_kw=None, **kw):
    r"""Continue a fold (saddle-node) of equilibria in two parameters and detect cusps.

    A fold of :math:`\mathbf f(\mathbf x; p_1, p_2) = 0` has a singular Jacobian
    :math:`\mathbf J`.  The fold curve is the solution branch, in :math:`p_2`, of the
    minimally augmented system in the unknowns :math:`(\mathbf x, p_1)`:

    .. math::

        \mathbf f(\mathbf x; p_1, p_2) = \mathbf 0, \qquad g(\mathbf x; p_1, p_2) = 0,
        \qquad
        \begin{bmatrix}\mathbf J & \mathbf b\\ \mathbf c^{\mathsf T} & 0\end{bmatrix}
        \begin{bmatrix}\mathbf v\\ g\end{bmatrix} =
        \begin{bmatrix}\mathbf 0\\ 1\end{bmatrix},

    with :math:`\mathbf b, \mathbf c` the left and right null vectors of :math:`\mathbf J` at
    the first fold (kept fixed); it is traced by :func:`~nvlib.continuation.continuation`
    (pseudo-arclength, so the curve is followed round its turning points in :math:`p_2`).

    The start: from the equilibrium ``x0`` at the system's parameters, the equilibria are
    continued in ``p1`` (:func:`~nvlib.continue_equilibria`, direction ``direction``) up to
    the first fold.

    **Cusps**: along the curve the fold's normal-form coefficient
    :math:`a = \tfrac12\mathbf w^{\mathsf T}\mathbf f_{\mathbf{xx}}[\mathbf v, \mathbf v]`
    (normalised) is evaluated; where it changes sign the two folds of a hysteresis loop merge
    (the fold curve has a cusp in the :math:`(p_1, p_2)` plane).  The cusp is then solved from
    :math:`\mathbf f = 0`, :math:`g = 0`, :math:`a = 0` in :math:`(\mathbf x, p_1, p_2)` by
    Newton (:func:`scipy.optimize.root`), starting from the interpolated point.
    :math:`\mathbf f_{\mathbf{xx}}` comes from a central difference of the Jacobian (step
    :math:`\epsilon^{1/4}`): give the system an analytic Jacobian for a cusp accurate to
    about 1e-9, otherwise expect about 1e-5.

    Parameters
    ----------
    system : System
        Autonomous.
    params : (str, str)
        ``(p1, p2)``: ``p1`` is free along the curve, ``p2`` the continuation parameter.
    x0 : array_like, shape (n_states,)
        An equilibrium at the system's parameters (residual checked).
    p2_range : (float, float)
        Window of ``p2`` for the fold curve (must contain its current value).
    p1_range : (float, float)
        Window of ``p1`` for the search of the first fold.
    direction : {+1, -1}
        Direction in ``p1`` of that search (the other direction is tried when it finds no
        fold).
    both : bool
        Continue the fold curve towards both decreasing and increasing ``p2`` (else only
        increasing).
    x0_tol : float
        Allowed relative residual of ``x0``.
    find_kw : dict, optional
        Passed to :func:`~nvlib.continue_equilibria` for the search.
    **kw
        Passed to :func:`~nvlib.continuation.continuation` for the fold curve (``ds``,
        ``ds_max``, ``max_steps`` ...).

    Returns
    -------
    FoldCurve
        ``status="no fold"`` when the search finds no fold; a continuation that loses the
        curve is reported in ``status``/``message`` (the part traced is kept).

    Raises
    ------
    ValueError
        For unknown or equal parameter names, a forced system, or an ``x0`` that is not an
        equilibrium.

    Notes
    -----
    Govaerts (2000), *Numerical Methods for Bifurcations of Dynamical Equilibria*, ch. 3;
    Kuznetsov (2004), sec. 8.2 and 10.2.

    Examples
    --------
    Imperfect pitchfork :math:`\dot x = h + \mu x - x^3`: folds on :math:`27h^2 = 4\mu^3`,
    cusp at the origin.

    >>> fc = continue_folds(ImperfectPitchfork(h=0.0, mu=1.0), ("h", "mu"), [1.0], (-0.5, 2.0))
    >>> c = fc.cusps[0]
    >>> bool(abs(c.values).max() < 1e-9)
    True
    """
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System, got {type(system).__name__}.")
    if (not isinstance(params, (tuple, list)) or len(params) != 2
            or params[0] == params[1] or not all(p in system.params for p in params)):
        raise ValueError(f"`params` must be two different parameter names of {system.name}, "
                         f"from {tuple(system.params)}; got {params!r}.")
    if system.period is not None:
        raise ValueError(f"`system` {system!r} is periodically forced: its equilibria are not "
                         "defined.")
    direction = check_sign("direction", direction)
    if not isinstance(both, (bool, np.bool_)):
        raise ValueError(f"`both` must be True or False, got {both!r}.")
    if find_kw is not None and not isinstance(find_kw, dict):
        raise ValueError(f"`find_kw` must be a dict of keywords of continue_equilibria or None, "
                         f"got {type(find_kw).__name__}.")
    rng1 = check_array("p1_range", p1_range, shape=(2,), finite=False)
    if np.any(np.isnan(rng1)) or not rng1[0] < rng1[1]:
        raise ValueError(f"`p1_range` must be (low, high) with low < high (infinite bounds "
                         f"allowed), got {p1_range!r}.")
    if not rng1[0] <= system.params[params[0]] <= rng1[1]:
        raise ValueError(f"`p1_range` = {p1_range!r} must contain {params[0]} = "
                         f"{system.params[params[0]]:g}, where the search for a fold starts.")
    taken = {"lam_range", "direction", "stability", "kind", "param_name", "state_names",
             "jac"} & set(kw)
    if taken:
        raise ValueError(f"{sorted(taken)} are set by continue_folds; do not pass them "
                         "(use p2_range, both, direction).")
    p1, p2 = params
    n = system.n_states
    x0 = system.check_state(x0, "x0")
    x0_tol = check_real("x0_tol", x0_tol, 0, low_open=True)
    res = float(np.max(np.abs(system.rhs(0.0, x0))))
    if not res <= x0_tol * (1.0 + float(np.max(np.abs(x0)))):
        raise ValueError(f"`x0` = {x0.tolist()} is not an equilibrium at {system.params}: "
                         f"max |f(x0)| = {res:.3g} > {x0_tol:g}; locate it first with "
                         "nv.find_fixed_point.")
    v20 = system.params[p2]
    rng2 = check_array("p2_range", p2_range, shape=(2,), finite=False)
    if np.any(np.isnan(rng2)) or not rng2[0] <= v20 <= rng2[1] or not rng2[0] < rng2[1]:
        raise ValueError(f"`p2_range` must be (low, high) containing {p2} = {v20:g}, got "
                         f"{p2_range!r}.")
    empty = dict(params=(p1, p2), x=np.zeros((n, 0)), values=np.zeros((2, 0)),
                 quadratic_coefficient=np.zeros(0), cusps=[], turning_points=[], branches=())
    # 1. the first fold in p1
    for d in (direction, -direction):
        search = continue_equilibria(system, p1, x0, p1_range, direction=d, **(find_kw or {}))
        folds = search.special("fold")
        if folds:
            break
    if not folds:
        return FoldCurve(**empty, start={}, success=False, status="no fold",
                         message=f"no fold of the equilibria in {p1} within {p1_range} from "
                                 f"x0 (search: {search.status}, {search.message})")
    fold = folds[0]
    xf, v1f = np.asarray(fold.u, float), float(fold.lam)
    J = system.with_params(**{p1: v1f}).jacobian(0.0, xf)
    U, _, Vt = np.linalg.svd(J)
    aug = _Augmented(system, p1, p2, U[:, -1], Vt[-1])
    u0 = np.append(xf, v1f)
    # 2. the fold curve in p2, both ways
    kw.setdefault("ds", 0.01)
    kw.setdefault("ds_max", 0.05)
    branches = []
    for d in ((-1, 1) if both else (1,)):
        branches.append(continuation(aug.F, u0, v20, lam_range=tuple(rng2), direction=d,
                                     stability=lambda u, lam: np.array([-1.0]),
                                     param_name=p2, state_names=system.states + (p1,), **kw))
    parts, turning = [], []
    for j, br in enumerate(branches):
        U_ = np.column_stack([br.u.T, br.lam]) if br.n_points else np.zeros((0, n + 2))
        if both and j == 0:
            U_ = U_[::-1]
        elif parts:
            U_ = U_[1:]
        # with a constant `stability` the only events are turns of the tangent in p2
        turning += [replace(sp, kind="turning point") for sp in br.special_points]
        parts.append(U_)
    Y = np.vstack(parts) if parts else np.zeros((0, n + 2))
    X, V1, V2 = Y[:, :n].T, Y[:, n], Y[:, n + 1]
    a = np.array([aug.quadratic(X[:, k], V1[k], V2[k]) for k in range(Y.shape[0])])
    # 3. cusps: sign changes of a, refined on f = 0, g = 0, a = 0
    cusps = []
    from scipy.optimize import root

    def cusp_system(z):
        x, v1, v2 = z[:n], z[n], z[n + 1]
        r = aug.F(np.append(x, v1), v2)
        return np.append(r, aug.quadratic(x, v1, v2))

    for k in range(Y.shape[0] - 1):
        if not (np.isfinite(a[k]) and np.isfinite(a[k + 1])) or a[k] * a[k + 1] > 0 \
                or a[k] == 0:
            continue
        th = a[k] / (a[k] - a[k + 1])
        z0 = Y[k] + th * (Y[k + 1] - Y[k])
        with np.errstate(all="ignore"):
            sol = root(cusp_system, z0, tol=1e-13)
        seg = np.linalg.norm(Y[k + 1] - Y[k])
        ok = (sol.success and np.all(np.isfinite(sol.x))
              and np.linalg.norm(sol.x - z0) <= 2 * seg + 1e-9
              and np.max(np.abs(cusp_system(sol.x))) < 1e-8)
        z = sol.x if ok else z0
        cusps.append(CuspPoint(x=z[:n].copy(), values=z[n:].copy(), index=k, refined=bool(ok)))
    ok_all = all(br.success for br in branches)
    status = "completed" if ok_all else next(br.status for br in branches if not br.success)
    msg = "; ".join(f"towards {'de' if (both and j == 0) else 'in'}creasing {p2}: {br.message}"
                    for j, br in enumerate(branches))
    msg = f"{len(cusps)} cusp(s); " + msg
    return FoldCurve(params=(p1, p2), x=X, values=np.vstack([V1, V2]),
                     quadratic_coefficient=a, cusps=cusps, turning_points=turning,
                     start=dict(x=xf, **{p1: v1f, p2: v20}), branches=tuple(branches),
                     success=ok_all, status=status, message=msg)
