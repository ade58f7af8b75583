r"""Non-resonant hard excitation and forced self-excited oscillators (lectures 36, 37).

**Hard forcing** (:func:`hard_resonance`).  For

.. math:: \ddot x + 2\mu\dot x + \omega_0^2x + \alpha_2x^2 + \alpha_3x^3 = F\cos\Omega t
   \qquad (\mu, \alpha_2, \alpha_3 \text{ small}, F = O(1)),

first-order multiple scales writes :math:`x = A e^{i\omega_0t} + \Lambda e^{i\Omega t}
+ \text{cc}` with the forced linear response :math:`\Lambda = F/[2(\omega_0^2 -
\Omega^2)]` (at the actual :math:`\Omega`) and removes from the first-order problem the
terms at :math:`e^{i\omega_0t}`:

.. math:: \dot A = -\mu A + \frac{i}{2\omega_0}\bigl[3\alpha_3A^2\bar A
   + 6\alpha_3\Lambda^2A + D\bigr],

where the drive D is :math:`\alpha_3\Lambda^3e^{i\sigma t}` (superharmonic,
:math:`3\Omega = \omega_0 + \sigma`), :math:`3\alpha_3\Lambda\bar A^2e^{i\sigma t}`
(subharmonic, :math:`\Omega = 3\omega_0 + \sigma`), :math:`\alpha_2\Lambda^2e^{i\sigma t}`
(quadratic superharmonic, :math:`2\Omega = \omega_0 + \sigma`) or
:math:`2\alpha_2\Lambda\bar Ae^{i\sigma t}` (quadratic subharmonic,
:math:`\Omega = 2\omega_0 + \sigma`) (Nayfeh & Mook 1979, secs. 4.1.3-4.1.4, 4.2).  With
:math:`B = Ae^{-i\sigma t}` (super) or :math:`Ae^{-i\sigma t/n}` (sub) the slow flow is
autonomous; its fixed points :math:`B = \tfrac12ae^{i\theta}` are the periodic responses

.. math:: x \approx a\cos(n\Omega t + \theta) + 2\Lambda\cos\Omega t \quad\text{or}\quad
   a\cos(\Omega t/n + \theta) + 2\Lambda\cos\Omega t .

The cubic subharmonic exists (Eq. 15.7 of lecture 15) only for
:math:`\sigma \ge 63\alpha_3\Lambda^2/(8\omega_0) + 2\mu^2\omega_0/(\alpha_3\Lambda^2)`, i.e.
between :math:`\Lambda_\pm^2 = \tfrac{4\omega_0}{63\alpha_3}[\sigma \pm
\sqrt{\sigma^2 - 63\mu^2}]`, and never for :math:`\sigma < \sqrt{63}\,\mu`.

**Forced van der Pol** (:func:`entrainment`).  For :math:`\ddot x - \varepsilon(1 - x^2)
\dot x + \omega_0^2x = F\cos\Omega t` with :math:`\Omega - \omega_0` and F of order
:math:`\varepsilon`, first-order averaging with :math:`x = a\cos(\Omega t + \varphi)` gives
:math:`\dot a = \tfrac{\varepsilon a}{2}(1 - \tfrac{a^2}{4}) - \tfrac{F}{2\omega_0}\sin\varphi`,
:math:`a\dot\varphi = -(\Omega - \omega_0)a - \tfrac{F}{2\omega_0}\cos\varphi` (the slow flow
of ``nvlib.perturbation.averaging`` with resonance="primary").  With :math:`\rho = a^2/4`,
:math:`\Delta = 2(\Omega - \omega_0)/\varepsilon` and :math:`G = [F/(2\varepsilon\omega_0)]^2`,
the locked (entrained) states satisfy :math:`\rho[(1 - \rho)^2 + \Delta^2] = G`; one is
stable when :math:`\rho > 1/2` (trace) and :math:`(1 - \rho)(1 - 3\rho) + \Delta^2 > 0`
(determinant).
The locking region is bounded by the saddle-node curve where the upper root is born,
:math:`\rho_+ = [2 + \sqrt{1 - 3\Delta^2}]/3`, :math:`G = 2\rho_+^2(1 - \rho_+)`, and by
the Hopf curve :math:`G = (\Delta^2 + 1/4)/2` (:math:`\rho = 1/2`), whichever is lower
(the saddle-node near :math:`\Delta = 0`, the Hopf curve for :math:`\Delta^2 \ge 1/3`);
outside it the response is quasi-periodic.
"""
from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import numpy as np

from ._validation import check_array, check_int, check_real, check_steps_per_period, check_work
from .results import GridStatesCurve, Result

__all__ = ["HardResonance", "hard_resonance", "ResonanceState", "ResonanceResponse",
           "HarmonicMap", "harmonic_map", "compare_regions", "Entrainment", "entrainment", "HARD_RESONANCES"]

#: (kind, n) cases of :func:`hard_resonance`.
HARD_RESONANCES = (("superharmonic", 3), ("subharmonic", 3), ("superharmonic", 2),
                   ("subharmonic", 2))


@dataclass(frozen=True, repr=False)
class ResonanceState(Result):
    """One fixed point of a hard-resonance slow flow (a periodic response).

    Attributes
    ----------
    Omega : float
        Forcing frequency, rad/s.
    amplitude : float
        a of the free-oscillation part (the line at n Omega or Omega / n).
    phase : float
        theta of ``x = a cos(n Omega t + theta) + 2 Lambda cos(Omega t)`` (super) or
        ``a cos(Omega t / n + theta) + ...`` (sub), rad.
    eigenvalues : ndarray, shape (2,)
        Of the slow flow's Jacobian, 1/s.
    stable : bool
    x0 : ndarray, shape (2,)
        The state (x, v) of this response at t = 0 (first order).
    kind : str
        "superharmonic" or "subharmonic".
    n : int
    Lambda : float
        Half the forced linear response, F / (2 (omega0^2 - Omega^2)).
    """

    Omega: float
    amplitude: float
    phase: float
    eigenvalues: np.ndarray
    stable: bool
    x0: np.ndarray
    kind: str = "subharmonic"
    n: int = 3
    Lambda: float = 0.0

    _no_plot_hint = "Plot the response curve it belongs to (HardResonance.response_curve)."

    @property
    def subharmonic(self):
        """The period multiple nu of :func:`nvlib.solve_harmonic_balance` (n or 1)."""
        return self.n if self.kind == "subharmonic" else 1

    def coefficients(self, n_harmonics):
        """This first-order response as harmonic-balance coefficients
        ``[c0, a1, b1, ..., aH, bH]`` of ``cos/sin(k Omega t / nu)`` (nu =
        :attr:`subharmonic`): a guess for :func:`nvlib.solve_harmonic_balance`."""
        H = check_int("n_harmonics", n_harmonics, self.n)
        z = np.zeros(2 * H + 1)
        k_free = 1 if self.kind == "subharmonic" else self.n
        k_forced = self.n if self.kind == "subharmonic" else 1
        z[2 * k_free - 1] += self.amplitude * math.cos(self.phase)
        z[2 * k_free] += -self.amplitude * math.sin(self.phase)
        z[2 * k_forced - 1] += 2 * self.Lambda
        return z

    def __repr__(self):
        return (f"ResonanceState(Omega={self.Omega:.6g}, a={self.amplitude:.6g}, "
                f"{'stable' if self.stable else 'unstable'})")


@dataclass(frozen=True, repr=False)
class ResonanceResponse(GridStatesCurve):
    """Steady states of a hard resonance at a grid of forcing frequencies.

    A :class:`~nvlib.results.ResponseCurve`: ``values``, ``amplitude`` and ``stable`` are
    flat arrays of every state at every frequency (frequency by frequency, ascending in
    amplitude); the at-a-value queries answer at the nearest grid frequency; the
    ``special_points`` are folds midway between neighbouring frequencies whose number of
    states differs (the trivial state of a subharmonic counts).

    Attributes
    ----------
    Omega : ndarray, shape (n,)
    states : tuple of tuple of ResonanceState
    label : str
    """

    Omega: np.ndarray
    states: tuple
    label: str = "multiple scales"

    param = "Omega"

    def _repr_body(self):
        n = [len(s) for s in self.states]
        return f"{self.label}, {self.Omega.size} frequencies, {min(n)}-{max(n)} states each"

    def plot(self, ax=None, color=None, label=None, **kwargs):
        """Branches joined across frequencies with the same number of states: stable solid,
        unstable dashed.  Returns the lines."""
        from .plotting import get_ax, plot_branch
        ax = get_ax(ax)
        if color is None:
            color = ax._get_lines.get_next_color()
        counts = self.n_states
        lines, i = [], 0
        while i < counts.size:
            j = i
            while j + 1 < counts.size and counts[j + 1] == counts[i]:
                j += 1
            for k in range(counts[i]):
                y = np.array([self.states[m][k].amplitude for m in range(i, j + 1)])
                st = np.array([self.states[m][k].stable for m in range(i, j + 1)], bool)
                lines += plot_branch(self.Omega[i:j + 1], y, st, ax=ax, color=color,
                                     label=None if lines else (label or self.label), **kwargs)
            i = j + 1
        ax.set_xlabel("forcing frequency Ω")
        ax.set_ylabel("amplitude a")
        return lines


@dataclass(frozen=True, repr=False)
class HardResonance(Result):
    r"""First-order multiple-scales slow flow of one hard resonance (:func:`hard_resonance`).

    Attributes
    ----------
    kind : {"superharmonic", "subharmonic"}
    n : {2, 3}
        n Omega ~ omega0 (super) or Omega ~ n omega0 (sub).
    omega0, mu, alpha2, alpha3, F : float
        Parameters of :class:`~nvlib.models.HardForcedOscillator`.
    """

    kind: str
    n: int
    omega0: float
    mu: float
    alpha2: float
    alpha3: float
    F: float
    Lambda_at: str = "actual"

    def _repr_body(self):
        return (f"{self.kind} 1:{self.n}" if self.kind == "subharmonic" else
                f"{self.kind} {self.n}:1") + f", mu={self.mu:g}, alpha2={self.alpha2:g}, " \
            f"alpha3={self.alpha3:g}, F={self.F:g}"

    # -- frequencies -----------------------------------------------------------------------
    @property
    def resonant_frequency(self):
        """The exactly resonant Omega: omega0 / n (super) or n omega0 (sub), rad/s."""
        return self.omega0 / self.n if self.kind == "superharmonic" else self.n * self.omega0

    def Lambda(self, Omega, F=None):
        r""":math:`\Lambda = F/[2(\omega_0^2 - \Omega^2)]` (array-valued)."""
        F = self.F if F is None else F
        W = np.asarray(Omega, float)
        if self.Lambda_at == "resonance":
            W = np.full(W.shape, self.resonant_frequency)
        return np.asarray(F, float) / (2.0 * (self.omega0**2 - W**2))

    def detuning(self, Omega):
        r""":math:`\sigma = n\Omega - \omega_0` (super) or :math:`\Omega - n\omega_0` (sub)."""
        W = np.asarray(Omega, float)
        return self.n * W - self.omega0 if self.kind == "superharmonic" else W - self.n * self.omega0

    def _coefs(self, Omega, F=None):
        L = self.Lambda(Omega, F)
        q = 3 * self.alpha3 / (8 * self.omega0)            # backbone: kappa = q a^2 + s0
        s0 = 3 * self.alpha3 * L**2 / self.omega0
        if self.kind == "superharmonic":
            c = (self.alpha3 * L**3 if self.n == 3 else self.alpha2 * L**2)
            return L, q, s0, c, self.detuning(Omega)
        c = 3 * self.alpha3 * L if self.n == 3 else 2 * self.alpha2 * L
        return L, q, s0, c, self.detuning(Omega) / self.n

    def slow_flow(self, B, Omega):
        r""":math:`\dot B` of the autonomous slow flow at complex ``B`` (array), 1/s."""
        L, q, s0, c, nu = self._coefs(Omega)
        B = np.asarray(B, complex)
        lin = -self.mu - 1j * nu + 1j * (3 * self.alpha3 * np.abs(B)**2 + 6 * self.alpha3 * L**2) \
            / (2 * self.omega0)
        if self.kind == "superharmonic":
            drive = c
        else:
            drive = c * np.conj(B)**(self.n - 1)
        return lin * B + 1j * drive / (2 * self.omega0)

    # -- steady states -----------------------------------------------------------------------
    def _amplitudes(self, Omega):
        """Positive amplitudes a of the nontrivial fixed points at one Omega."""
        L, q, s0, c, nu = (float(v) for v in self._coefs(Omega))
        w0, mu = self.omega0, self.mu
        e = s0 - nu                                        # lhs = mu^2 + (q r + e)^2, r = a^2
        if self.kind == "superharmonic":
            coef = [q * q, 2 * q * e, e * e + mu * mu, -c * c / w0**2]
        elif self.n == 3:
            coef = [q * q, 2 * q * e - c * c / (16 * w0**2), e * e + mu * mu]
        else:
            coef = [q * q, 2 * q * e, e * e + mu * mu - c * c / (4 * w0**2)]
        roots = np.roots(coef)
        scale = max(1.0, float(np.max(np.abs(roots)))) if roots.size else 1.0
        rr = np.sort(roots[(np.abs(roots.imag) <= 1e-9 * scale) & (roots.real > 1e-14)].real)
        return np.sqrt(rr)

    def _state(self, Omega, a):
        L, q, s0, c, nu = (float(v) for v in self._coefs(Omega))
        w0 = self.omega0
        lin = -self.mu + 1j * (q * a**2 + s0 - nu)
        if a == 0:
            theta = 0.0
        elif self.kind == "superharmonic":
            theta = float(np.angle(-1j * c / (2 * w0) / lin))
        else:                                              # lin B + i c conj(B)^(n-1)/(2 w0) = 0
            z = -lin * 2 * w0 / (1j * c) / (a / 2)**(self.n - 2)   # = e^{-i n theta}
            theta = float(-np.angle(z) / self.n)
        B = 0.5 * a * cmath.exp(1j * theta)
        a3, mu_, n_ = self.alpha3, self.mu, self.n
        sup = self.kind == "superharmonic"

        def rhs(z):
            lin = -mu_ - 1j * nu + 1j * (3 * a3 * abs(z)**2 + 6 * a3 * L * L) / (2 * w0)
            drive = c if sup else c * z.conjugate()**(n_ - 1)
            return lin * z + 1j * drive / (2 * w0)

        h = 1e-7 * (1.0 + abs(B))
        d1 = (rhs(B + h) - rhs(B - h)) / (2 * h)
        d2 = (rhs(B + 1j * h) - rhs(B - 1j * h)) / (2 * h)
        tr, det = d1.real + d2.imag, d1.real * d2.imag - d2.real * d1.imag
        root = cmath.sqrt(tr * tr - 4 * det)
        eig = np.array([(tr + root) / 2, (tr - root) / 2])
        stable = bool(np.all(eig.real < -1e-12 * (1 + np.abs(eig).max())))
        freq = self.n * Omega if self.kind == "superharmonic" else Omega / self.n
        x0 = np.array([a * math.cos(theta) + 2 * float(L), -a * freq * math.sin(theta)])
        return ResonanceState(Omega=float(Omega), amplitude=float(a), phase=theta,
                              eigenvalues=eig, stable=stable, x0=x0, kind=self.kind, n=self.n,
                              Lambda=float(L))

    def steady_states(self, Omega):
        """Every first-order steady state at one forcing frequency, ascending in amplitude.

        A subharmonic includes the trivial state a = 0 (the pure forced response).

        Returns
        -------
        list of ResonanceState
        """
        Omega = self._check_Omega(Omega)
        amps = list(self._amplitudes(Omega))
        if self.kind == "subharmonic":
            amps = [0.0] + amps
        return [self._state(Omega, a) for a in amps]

    def _check_Omega(self, Omega):
        Omega = check_real("Omega", Omega, 0, low_open=True)
        if abs(Omega - self.omega0) < 1e-9 * self.omega0:
            raise ValueError(f"`Omega` = {Omega!r} equals omega0: the forcing is primary-"
                             "resonant, not a hard-forcing (non-resonant) case.")
        return Omega

    def response_curve(self, values, label=None):
        """Steady states on a grid of forcing frequencies → :class:`ResonanceResponse`."""
        W = check_array("values", values, ndim=1)
        if np.any(W <= 0) or np.any(np.abs(W - self.omega0) < 1e-9 * self.omega0):
            raise ValueError("`values` must be forcing frequencies > 0 and != omega0.")
        states = (self._grid_states(W) if self.alpha3 != 0 else
                  tuple(tuple(self.steady_states(w)) for w in W))
        return ResonanceResponse(Omega=W, states=states,
                                 label=label or f"multiple scales ({self.kind})")

    def _grid_states(self, W):
        """:meth:`steady_states` at every frequency of ``W`` at once (``alpha3`` != 0):
        the same polynomial in r = a^2 (its companion matrices' eigenvalues, as np.roots),
        the same root filter, phase and finite-difference Jacobian, vectorised over the
        grid (a redraw of the lecture 36/37 explorers solves 121 frequencies)."""
        L, q, s0, c, nu = self._coefs(W)
        L, s0, c, nu = (np.broadcast_to(np.asarray(v, float), W.shape) for v in (L, s0, c, nu))
        q = float(q)
        w0, mu, n = self.omega0, self.mu, self.n
        e = s0 - nu
        one = np.ones_like(W)
        if self.kind == "superharmonic":
            coef = [q * q * one, 2 * q * e, e * e + mu * mu, -c * c / w0**2]
        elif n == 3:
            coef = [q * q * one, 2 * q * e - c * c / (16 * w0**2), e * e + mu * mu]
        else:
            coef = [q * q * one, 2 * q * e, e * e + mu * mu - c * c / (4 * w0**2)]
        d = len(coef) - 1
        comp = np.zeros(W.shape + (d, d))
        comp[:, 0, :] = -np.stack(coef[1:], axis=-1) / coef[0][:, None]
        comp[:, np.arange(1, d), np.arange(d - 1)] = 1.0
        roots = np.linalg.eigvals(comp)                    # (n_W, d)
        scale = np.maximum(1.0, np.max(np.abs(roots), axis=1, keepdims=True))
        keep = (np.abs(roots.imag) <= 1e-9 * scale) & (roots.real > 1e-14)
        r = np.sort(np.where(keep, roots.real, np.inf), axis=1)
        counts = keep.sum(axis=1)
        amps = np.sqrt(r)
        if self.kind == "subharmonic":                     # the trivial state first
            amps = np.concatenate([np.zeros((W.size, 1)), amps], axis=1)
            counts = counts + 1
        rows, cols = np.nonzero(np.arange(amps.shape[1]) < counts[:, None])
        a = amps[rows, cols]
        Lk, ck, nuk, s0k = L[rows], c[rows], nu[rows], s0[rows]
        lin = -mu + 1j * (q * a**2 + s0k - nuk)
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.kind == "superharmonic":
                theta = np.angle(-1j * ck / (2 * w0) / lin)
            else:
                theta = -np.angle(-lin * 2 * w0 / (1j * ck) / (a / 2)**(n - 2)) / n
        theta = np.where(a == 0, 0.0, theta)
        B = 0.5 * a * np.exp(1j * theta)
        a3, sup = self.alpha3, self.kind == "superharmonic"

        def rhs(z):
            lin = -mu - 1j * nuk + 1j * (3 * a3 * np.abs(z)**2 + 6 * a3 * Lk * Lk) / (2 * w0)
            drive = ck if sup else ck * np.conj(z)**(n - 1)
            return lin * z + 1j * drive / (2 * w0)

        h = 1e-7 * (1.0 + np.abs(B))
        d1 = (rhs(B + h) - rhs(B - h)) / (2 * h)
        d2 = (rhs(B + 1j * h) - rhs(B - 1j * h)) / (2 * h)
        tr, det = d1.real + d2.imag, d1.real * d2.imag - d2.real * d1.imag
        root = np.sqrt((tr * tr - 4 * det).astype(complex))
        eig = np.stack([(tr + root) / 2, (tr - root) / 2], axis=1)
        stable = np.all(eig.real < -1e-12 * (1 + np.abs(eig).max(axis=1, keepdims=True)), axis=1)
        freq = n * W[rows] if sup else W[rows] / n
        x0 = np.stack([a * np.cos(theta) + 2 * Lk, -a * freq * np.sin(theta)], axis=1)
        out = [[] for _ in W]
        for k, i in enumerate(rows):
            out[i].append(ResonanceState(Omega=float(W[i]), amplitude=float(a[k]),
                                         phase=float(theta[k]), eigenvalues=eig[k],
                                         stable=bool(stable[k]), x0=x0[k], kind=self.kind,
                                         n=n, Lambda=float(Lk[k])))
        return tuple(tuple(states) for states in out)

    def stable_response(self, Omega):
        """The stable nontrivial state of largest amplitude at ``Omega``.

        Raises
        ------
        ValueError
            Naming ``Omega`` (and ``F``) when the forcing cannot produce the resonance
            there: no stable nontrivial state (e.g. a subharmonic below its existence
            threshold).
        """
        st = [s for s in self.steady_states(Omega) if s.stable and s.amplitude > 0]
        if not st:
            msg = (f"`Omega` = {Omega:.6g} with `F` = {self.F:.6g}: the forcing cannot produce "
                   f"a stable {self.kind} response here")
            if self.kind == "subharmonic" and self.n == 3:
                lo, hi = self.existence_boundary(Omega)
                msg += (f"; it exists for F in [{lo:.6g}, {hi:.6g}]" if np.isfinite(lo) else
                        f"; it needs Omega >= {self.threshold_frequency():.6g}")
            raise ValueError(msg + ".")
        return st[-1]

    # -- subharmonic existence -------------------------------------------------------------
    def exists(self, Omega, F):
        """Closed-form existence of a nontrivial first-order steady state (subharmonic),
        boolean array of the broadcast shape of ``Omega`` and ``F``."""
        if self.kind != "subharmonic":
            raise ValueError("`exists` applies to kind='subharmonic'.")
        W, F = np.broadcast_arrays(np.asarray(Omega, float), np.asarray(F, float))
        L, q, s0, c, nu = self._coefs(W, F)
        w0, mu = self.omega0, self.mu
        if self.n == 3:                                    # q^2 r^2 + (2 q e - K) r + e^2 + mu^2
            e, K = s0 - nu, c**2 / (16 * w0**2)
            b = 2 * q * e - K
            return (b**2 - 4 * q**2 * (e**2 + mu**2) >= 0) & (-b > 0) if self.alpha3 \
                else np.zeros(W.shape, bool)
        g = c**2 / (4 * w0**2) - mu**2                     # kappa = nu +- sqrt(g) = q r + s0
        with np.errstate(invalid="ignore"):
            sq = np.sqrt(np.where(g >= 0, g, np.nan))
            r1, r2 = (nu + sq - s0) / q, (nu - sq - s0) / q
        return (g >= 0) & ((r1 > 0) | (r2 > 0))

    def existence_boundary(self, Omega):
        r"""(F_low, F_high) of the cubic subharmonic at each ``Omega`` (closed form).

        :math:`F_\pm = 2|\omega_0^2 - \Omega^2|\Lambda_\pm`, :math:`\Lambda_\pm^2 =
        \tfrac{4\omega_0}{63|\alpha_3|}[|\sigma| \pm \sqrt{\sigma^2 - 63\mu^2}]` with
        :math:`\sigma\alpha_3 > 0`; NaN where no forcing produces it.
        """
        if (self.kind, self.n) != ("subharmonic", 3):
            raise ValueError("`existence_boundary` applies to the cubic subharmonic "
                             "(kind='subharmonic', n=3).")
        W = np.asarray(Omega, float)
        s = self.detuning(W) * np.sign(self.alpha3)
        disc = s**2 - 63 * self.mu**2
        ok = (s > 0) & (disc >= 0)
        with np.errstate(invalid="ignore"):
            root = np.sqrt(np.where(ok, disc, np.nan))
            k = 4 * self.omega0 / (63 * abs(self.alpha3))
            scale = 2 * np.abs(self.omega0**2 - W**2)
            lo, hi = scale * np.sqrt(k * (s - root)), scale * np.sqrt(k * (s + root))
        lo, hi = np.where(ok, lo, np.nan), np.where(ok, hi, np.nan)
        return (float(lo), float(hi)) if np.ndim(Omega) == 0 else (lo, hi)

    def threshold_frequency(self):
        r"""The tip of the cubic subharmonic region, :math:`\Omega = 3\omega_0 +
        \sqrt{63}\,\mu\operatorname{sign}\alpha_3` (rad/s)."""
        if (self.kind, self.n) != ("subharmonic", 3):
            raise ValueError("`threshold_frequency` applies to kind='subharmonic', n=3.")
        return 3 * self.omega0 + math.sqrt(63) * self.mu * math.copysign(1.0, self.alpha3)

    def system(self, Omega, F=None):
        """The :class:`~nvlib.models.HardForcedOscillator` at ``Omega`` (and ``F``)."""
        from .models import HardForcedOscillator
        return HardForcedOscillator(omega0=self.omega0, mu=self.mu, alpha2=self.alpha2,
                                    alpha3=self.alpha3, F=self.F if F is None else F,
                                    Omega=Omega)

    def plot(self, ax=None, values=None, **kwargs):
        """Response curve on ``values`` (default ±8 % around the resonant frequency)."""
        W0 = self.resonant_frequency
        W = np.linspace(0.92 * W0, 1.08 * W0, 200) if values is None else values
        return self.response_curve(W).plot(ax=ax, **kwargs)


def hard_resonance(kind, n=3, *, omega0=1.0, mu, alpha2=0.0, alpha3=0.0, F, Lambda_at="actual"):
    r"""First-order multiple-scales analysis of a super- or subharmonic resonance.

    Of :math:`\ddot x + 2\mu\dot x + \omega_0^2x + \alpha_2x^2 + \alpha_3x^3 = F\cos
    \Omega t` (see the module docstring for the slow flow).

    Parameters
    ----------
    kind : {"superharmonic", "subharmonic"}
    n : {2, 3}
        3: cubic (needs ``alpha3``); 2: quadratic (needs ``alpha2``; the cubic term bends
        the backbone and, for the subharmonic, limits its amplitude: it needs ``alpha3``).
    omega0 : float
        Linear natural frequency (rad/s, > 0).
    mu : float
        Damping, 1/s (>= 0).
    alpha2, alpha3 : float
        Quadratic and cubic coefficients.
    F : float
        Hard forcing amplitude (!= 0).
    Lambda_at : {"actual", "resonance"}
        Evaluate :math:`\Lambda` at the actual Omega (default) or the resonant one.

    Returns
    -------
    HardResonance

    Raises
    ------
    ValueError
        Naming the argument: an unknown ``kind``/``n``, or a case the nonlinearity cannot
        produce at first order (``alpha3 = 0`` for n = 3, ``alpha2 = 0`` for n = 2,
        ``alpha3 = 0`` for the quadratic subharmonic, whose amplitude it limits).

    Examples
    --------
    >>> import nvlib as nv
    >>> sub = nv.hard_resonance("subharmonic", mu=0.02, alpha3=0.2, F=4.0)
    >>> round(sub.threshold_frequency(), 6)
    3.158745
    >>> [round(s.amplitude, 4) for s in sub.steady_states(3.3)]
    [0.0, 0.8783, 1.1851]
    """
    if kind not in ("superharmonic", "subharmonic"):
        raise ValueError(f"`kind` must be 'superharmonic' or 'subharmonic', got {kind!r}.")
    n = check_int("n", n, 2, 3)
    omega0 = check_real("omega0", omega0, 0, low_open=True)
    mu = check_real("mu", mu, 0)
    alpha2, alpha3 = check_real("alpha2", alpha2), check_real("alpha3", alpha3)
    F = check_real("F", F)
    if F == 0:
        raise ValueError("`F` must be != 0: a hard resonance needs a forcing.")
    if n == 3 and alpha3 == 0:
        raise ValueError(f"`alpha3` = 0: a {kind} resonance of order 3 needs a cubic term.")
    if n == 2 and alpha2 == 0:
        raise ValueError(f"`alpha2` = 0: a {kind} resonance of order 2 needs a quadratic term.")
    if n == 2 and kind == "subharmonic" and alpha3 == 0:
        raise ValueError("`alpha3` = 0: at first order the quadratic subharmonic grows without "
                         "bound (a parametric instability of the forced response); a cubic "
                         "term alpha3 != 0 limits its amplitude.")
    if Lambda_at not in ("actual", "resonance"):
        raise ValueError(f"`Lambda_at` must be 'actual' or 'resonance', got {Lambda_at!r}.")
    return HardResonance(kind=kind, n=n, omega0=omega0, mu=mu, alpha2=alpha2, alpha3=alpha3,
                         F=F, Lambda_at=Lambda_at)


# ---------------------------------------------------------------------------------------
# Simulated spectral lines on a grid (a compiled ensemble per forcing frequency)
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class HarmonicMap(Result):
    """Result of :func:`harmonic_map`: one spectral line of simulated steady states.

    Attributes
    ----------
    param : (str, str)
        ("Omega", "F").
    values : (ndarray, ndarray)
        Grids of Omega (n1,) and F (n2,).
    ratio : Fraction
        The line read, at ``ratio`` x Omega (1/3: the subharmonic of order 1/3; 3: the
        superharmonic).
    component : ndarray, shape (n2, n1)
        Largest amplitude of that line over the seeded initial states.
    fundamental : ndarray, shape (n2, n1)
        Amplitude of the line at Omega (of the same member).
    threshold : float
        A grid point "has" the line where ``component > threshold``.
    n_seeds : int
    escaped : ndarray of bool, shape (n2, n1)
        Every seeded member escaped (``max_amplitude``).
    """

    param: tuple
    values: tuple
    ratio: object
    component: np.ndarray
    fundamental: np.ndarray
    threshold: float
    n_seeds: int
    escaped: np.ndarray

    def _repr_body(self):
        return (f"line {self.ratio} x Omega, {self.values[0].size} x {self.values[1].size} "
                f"grid, {int(self.exists.sum())} points above {self.threshold:g}")

    @property
    def success(self):
        return not bool(self.escaped.any())

    @property
    def status(self):
        return "escaped" if self.escaped.any() else "completed"

    @property
    def message(self):
        return (f"{int(self.escaped.sum())} grid points escaped" if self.escaped.any()
                else "Every grid point reached a bounded steady state.")

    @property
    def exists(self):
        """Boolean mask (n2, n1): the line was reached from some seed."""
        return self.component > self.threshold

    def agreement(self, predicted):
        """Fraction of grid points where ``exists`` equals the boolean mask ``predicted``."""
        predicted = np.asarray(predicted, bool)
        if predicted.shape != self.component.shape:
            raise ValueError(f"`predicted` must have shape {self.component.shape}, got "
                             f"{predicted.shape}.")
        return float(np.mean(predicted == self.exists))

    def mismatch_distance(self, predicted):
        """Largest grid distance (cells) from a disagreement with the mask ``predicted`` to
        the boundary of ``predicted`` (see :func:`compare_regions`)."""
        self.agreement(predicted)                          # shape check
        return compare_regions(self.exists, predicted)[1]

    def plot(self, ax=None, **kwargs):
        """The line's amplitude as a colour map, its existence contour in white."""
        from .plotting import get_ax
        ax = get_ax(ax)
        kwargs.setdefault("cmap", "magma")
        kwargs.setdefault("shading", "nearest")
        art = [ax.pcolormesh(self.values[0], self.values[1], self.component, **kwargs)]
        if self.exists.any() and not self.exists.all():
            art.append(ax.contour(self.values[0], self.values[1], self.exists.astype(float),
                                  [0.5], colors="w", linewidths=0.8))
        ax.set_xlabel("forcing frequency Ω")
        ax.set_ylabel("forcing amplitude F")
        return art


def compare_regions(simulated, predicted):
    """Agreement of two boolean masks on one grid, and where they disagree.

    Parameters
    ----------
    simulated, predicted : array_like of bool, same 2-D shape
        E.g. ``HarmonicMap.exists`` or ``ArnoldTongues.locked(1, 1)``, and a closed-form
        mask (``HardResonance.exists``, ``Entrainment.locked``).

    Returns
    -------
    (float, int)
        The fraction of grid points where they agree, and the largest grid distance
        (Chebyshev, in cells) from a disagreement to the nearest boundary cell of
        ``predicted`` (a cell with a neighbour of the other value); 0 when they agree
        everywhere.  A small distance means the two regions differ only by a shift of
        their boundary.
    """
    sim = np.asarray(simulated, bool)
    pred = np.asarray(predicted, bool)
    if sim.ndim != 2 or sim.shape != pred.shape:
        raise ValueError(f"`simulated` and `predicted` must be 2-D masks of one shape, got "
                         f"{sim.shape} and {pred.shape}.")
    pad = np.pad(pred, 1, mode="edge")
    edge = np.zeros_like(pred)
    n2, n1 = pred.shape
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            edge |= pad[1 + di:1 + di + n2, 1 + dj:1 + dj + n1] != pred
    bad = np.argwhere(pred != sim)
    if bad.size == 0:
        return 1.0, 0
    good = np.argwhere(edge)
    if good.size == 0:
        return float(np.mean(pred == sim)), int(max(n1, n2))
    d = np.abs(bad[:, None, :] - good[None, :, :]).max(axis=2).min(axis=1)
    return float(np.mean(pred == sim)), int(d.max())


def _harmonic_column(job):
    (system, W, F, X0, ratio, n_transient, n_record, spp, max_amplitude) = job
    from .ensemble import integrate_ensemble
    T = 2 * math.pi / W
    sysW = system.with_params(Omega=W)
    N = X0.shape[1]
    params = {"F": np.repeat(F, N // F.size)}
    esc = np.zeros(N, bool)
    Xe = X0
    if n_transient:
        run = integrate_ensemble(sysW, X0, n_transient * T, T / spp, params=params,
                                 max_amplitude=max_amplitude)
        esc |= run.escaped
        Xe = np.nan_to_num(run.x[:, -1], nan=0.0)
    rec = integrate_ensemble(sysW, Xe, (n_transient * T, (n_transient + n_record) * T), T / spp,
                             sample_every=1, params=params, max_amplitude=max_amplitude)
    esc |= rec.escaped
    x = np.nan_to_num(rec.x[0, :-1])                      # n_record * spp samples, whole periods
    t = rec.t[:-1]
    c_line = 2 * np.abs(np.mean(x * np.exp(-1j * W * ratio * t)[:, None], axis=0))
    c_one = 2 * np.abs(np.mean(x * np.exp(-1j * W * t)[:, None], axis=0))
    c_line[esc], c_one[esc] = np.nan, np.nan
    return c_line, c_one, esc


def harmonic_map(system, values, *, ratio=(1, 3), n_seeds=4, seed=0, x0_amplitude=1.0,
                 n_transient=300, n_record=None, steps_per_period=32, threshold=0.02,
                 max_amplitude=1e3, executor=None, progress=False):
    r"""Amplitude of the spectral line at (p/q) Omega on a grid of (Omega, F), by simulation.

    For every grid point, ``n_seeds`` initial states (fixed seed) are integrated with
    :func:`nvlib.integrate_ensemble` (compiled RK4, one ensemble per forcing frequency:
    every F and every seed) for ``n_transient`` forcing periods; over the next
    ``n_record`` periods (a multiple of q, so that the line falls on a DFT bin) its
    amplitude is :math:`2|\langle x\,e^{-i(p/q)\Omega t}\rangle|`, the largest over the
    seeds is kept.  Each initial state is the forced linear response
    :math:`2\Lambda = F/(\omega_0^2 - \Omega^2)` plus a free oscillation at (p/q) Omega of
    random amplitude in [0.2, 1] ``x0_amplitude`` and random phase.  With ratio 1/3 this
    maps the existence region of the 1/3 subharmonic; with one F and ratio 3 it traces a
    superharmonic response curve.

    Parameters
    ----------
    system : System
        A periodically forced oscillator with parameters ``Omega``, ``F`` and ``omega0``
        (e.g. :class:`~nvlib.models.HardForcedOscillator`).
    values : (array_like, array_like)
        Grids of Omega (n1,) and F (n2,).
    ratio : (int, int)
        (p, q): the line at (p/q) Omega (default 1/3).
    n_seeds, seed : int
        Initial states per grid point (>= 1), random seed (>= 0).
    x0_amplitude : float
        Scale of the seeded free oscillation (> 0); it must exceed the unstable branch
        that separates the basins for the subharmonic to be found.
    n_transient, n_record : int
        Forcing periods discarded and analysed (default ``n_record`` = 4 q).
    steps_per_period : int
        RK4 steps per forcing period (>= 4).
    threshold : float
        Line amplitude above which a point "has" the line (> 0).
    max_amplitude : float
        Escape box; escaped members are NaN and reported on the result.
    executor, progress
        Forcing frequencies run as separate jobs (``concurrent.futures``-style; the
        compiled kernel releases the GIL, so threads run in parallel); progress bar.

    Returns
    -------
    HarmonicMap

    Examples
    --------
    >>> import nvlib as nv
    >>> sys_ = nv.HardForcedOscillator(mu=0.02, alpha3=0.2)
    >>> m = nv.harmonic_map(sys_, ([3.1, 3.3], [4.0]), x0_amplitude=3.0, n_transient=150)
    >>> m.exists.tolist()
    [[False, True]]
    """
    from fractions import Fraction
    from .sweeps import map_parameters
    for k in ("Omega", "F"):
        system.check_param(k, "system")
    if not (isinstance(values, (tuple, list)) and len(values) == 2):
        raise ValueError("`values` must be a pair (Omega grid, F grid).")
    W = check_array("values[0]", values[0], ndim=1)
    Fv = check_array("values[1]", values[1], ndim=1)
    if np.any(W <= 0):
        raise ValueError("`values[0]` (the Omega grid) must be > 0.")
    if not (isinstance(ratio, (tuple, list)) and len(ratio) == 2):
        raise ValueError(f"`ratio` must be a pair (p, q) of whole numbers >= 1, got {ratio!r}.")
    p_, q_ = check_int("ratio[0]", ratio[0], 1), check_int("ratio[1]", ratio[1], 1)
    frac = Fraction(p_, q_)
    n_seeds = check_int("n_seeds", n_seeds, 1, 10_000)
    seed = check_int("seed", seed, 0)
    x0_amplitude = check_real("x0_amplitude", x0_amplitude, 0, low_open=True)
    n_transient = check_int("n_transient", n_transient, 0)
    q = frac.denominator
    n_record = 4 * q if n_record is None else check_int("n_record", n_record, 1)
    if n_record % q:
        raise ValueError(f"`n_record` must be a multiple of q = {q}, got {n_record}.")
    spp = check_steps_per_period(steps_per_period)
    threshold = check_real("threshold", threshold, 0, low_open=True)
    max_amplitude = check_real("max_amplitude", max_amplitude, 0, low_open=True)
    check_work(W.size * Fv.size * n_seeds * (n_transient + n_record) * spp,
               ("values", "n_seeds", "n_transient", "n_record", "steps_per_period"))
    rng = np.random.default_rng(seed)
    amp = x0_amplitude * rng.uniform(0.2, 1.0, n_seeds)
    ph = rng.uniform(0, 2 * np.pi, n_seeds)
    w0 = float(system.params.get("omega0", 1.0))
    jobs = []
    for w in W:
        L = Fv / (2 * (w0**2 - w**2))                      # forced linear response
        X0 = np.empty((2, Fv.size * n_seeds))
        X0[0] = (2 * L[:, None] + (amp * np.cos(ph))[None, :]).ravel()
        X0[1] = np.tile(-amp * (w * float(frac)) * np.sin(ph), Fv.size)
        jobs.append((system, float(w), Fv, X0, float(frac), n_transient, n_record, spp,
                     max_amplitude))
    parts = map_parameters(_harmonic_column, jobs, executor=executor, progress=progress,
                           desc="harmonic map")
    shape = (Fv.size, n_seeds)
    comp = np.empty((Fv.size, W.size))
    one = np.empty((Fv.size, W.size))
    esc = np.empty((Fv.size, W.size), bool)
    rows = np.arange(Fv.size)
    for j, (cs, c1, e) in enumerate(parts):
        cs, c1, e = cs.reshape(shape), c1.reshape(shape), e.reshape(shape)
        k = np.argmax(np.where(np.isnan(cs), -1.0, cs), axis=1)
        comp[:, j] = cs[rows, k]
        one[:, j] = c1[rows, k]
        esc[:, j] = e.all(axis=1)
    return HarmonicMap(param=("Omega", "F"), values=(W, Fv), ratio=frac, component=comp,
                       fundamental=one, threshold=threshold, n_seeds=n_seeds, escaped=esc)


# ---------------------------------------------------------------------------------------
# Forced van der Pol: entrainment by averaging
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class Entrainment(Result):
    r"""First-order averaging of the forced van der Pol oscillator (:func:`entrainment`).

    :math:`\ddot x - \varepsilon(1 - x^2)\dot x + \omega_0^2x = F\cos\Omega t`,
    :math:`x = a\cos(\Omega t + \varphi)`:
    :math:`\dot a = \tfrac{\varepsilon a}{2}(1 - \tfrac{a^2}{4}) - \tfrac{F}{2\omega_0}\sin
    \varphi`, :math:`a\dot\varphi = -(\Omega - \omega_0)a - \tfrac{F}{2\omega_0}\cos\varphi`.

    Attributes
    ----------
    eps, omega0 : float
    """

    eps: float
    omega0: float = 1.0

    def _repr_body(self):
        return f"eps={self.eps:g}, omega0={self.omega0:g}"

    def scaled(self, Omega, F):
        r"""(Delta, G): :math:`\Delta = 2(\Omega - \omega_0)/\varepsilon`,
        :math:`G = [F/(2\varepsilon\omega_0)]^2` (arrays of the broadcast shape)."""
        W, F = np.broadcast_arrays(np.asarray(Omega, float), np.asarray(F, float))
        return 2 * (W - self.omega0) / self.eps, (F / (2 * self.eps * self.omega0))**2

    def states(self, Omega, F):
        """Locked (1:1) steady states at one (Omega, F): list of dicts with ``amplitude``,
        ``phase``, ``eigenvalues`` (of the averaged flow, 1/s), ``stable`` and ``x0``."""
        Omega = check_real("Omega", Omega, 0, low_open=True)
        F = check_real("F", F)
        D, G = self.scaled(Omega, F)
        roots = np.roots([1.0, -2.0, 1.0 + D**2, -G])
        rho = np.sort(roots[(np.abs(roots.imag) < 1e-9) & (roots.real > 0)].real)
        out = []
        e = self.eps
        for r in rho:
            a = 2 * math.sqrt(r)
            k = F / (2 * self.omega0)
            s = (e * a / 2 * (1 - a * a / 4)) / k if F else 0.0
            c = -(Omega - self.omega0) * a / k if F else 0.0
            phi = math.atan2(s, c)
            tr = e * (1 - 2 * r)
            det = (e * e / 4) * ((1 - 3 * r) * (1 - r) + D * D)
            disc = complex(tr * tr - 4 * det) ** 0.5
            eig = np.array([(tr + disc) / 2, (tr - disc) / 2])
            out.append(dict(amplitude=a, phase=phi, eigenvalues=eig,
                            stable=bool(tr < 0 and det > 0),
                            x0=np.array([a * math.cos(phi), -a * Omega * math.sin(phi)])))
        return out

    def locked(self, Omega, F):
        """Closed-form mask: a stable locked state exists (broadcast arrays)."""
        D, G = self.scaled(Omega, F)
        return G > self._G_boundary(D)

    def _G_boundary(self, D):
        D = np.abs(np.asarray(D, float))
        hopf = 0.5 * (D**2 + 0.25)
        # saddle-node where the upper root is born: 3 rho^2 - 4 rho + 1 + D^2 = 0,
        # rho = (2 + sqrt(1 - 3 D^2))/3 in [2/3, 1], G = 2 rho^2 (1 - rho)
        rho = (2 + np.sqrt(np.maximum(1 - 3 * D**2, 0.0))) / 3
        sn = np.where(D**2 < 1 / 3, 2 * rho**2 * (1 - rho), np.inf)
        return np.minimum(sn, hopf)

    def locking_boundary(self, Omega):
        r"""Smallest F that entrains at each ``Omega`` (closed form): the lower of the
        saddle-node and Hopf curves (module docstring); :math:`F = 2\varepsilon\omega_0
        \sqrt{G}`."""
        W = np.asarray(Omega, float)
        D, _ = self.scaled(W, 0.0)
        out = 2 * self.eps * self.omega0 * np.sqrt(self._G_boundary(D))
        return float(out) if np.ndim(Omega) == 0 else out

    def locked_state(self, Omega, F):
        """The stable locked state at (Omega, F).

        Raises
        ------
        ValueError
            Naming ``Omega`` and ``F`` when (Omega, F) lies outside the locking region (the
            response there is quasi-periodic).
        """
        st = [s for s in self.states(Omega, F) if s["stable"]]
        if not st:
            raise ValueError(f"`Omega` = {Omega:.6g}, `F` = {F:.6g} lies outside the locking "
                             f"region (F must exceed {self.locking_boundary(Omega):.6g} at this "
                             "Omega): no entrained response, the motion is quasi-periodic.")
        return st[-1]

    def rotation_number(self, Omega, F, t_record=None, dt=None):
        r"""Rotation number predicted by the averaged flow (array-valued in ``Omega``).

        1 where a stable locked state exists; elsewhere :math:`\rho = 1 +
        \langle\dot\varphi\rangle/\Omega`, the mean drift of the phase of the averaged
        equations over the whole slip cycles completed in ``t_record`` (after a transient
        of :math:`20/\varepsilon`, from the free limit cycle a = 2).  The averaged flow is
        integrated by fixed-step RK4 (step ``dt``, default :math:`0.2/\max(\varepsilon,
        |\Omega - \omega_0|, F/2\omega_0)`) for all frequencies at once.  A quasi-periodic response has
        an irrational rho: the free oscillation runs at :math:`\rho\Omega`, pulled from
        :math:`\omega_0` towards the forcing frequency.

        Parameters
        ----------
        Omega : float or array_like
        F : float
        t_record : float, optional
            Length of the averaging record, s (default 20 slip periods of the fastest
            slipping member, at least 100/eps).  A member that completes no slip cycle
            in it is reported as locked.
        dt : float, optional
        """
        W = np.atleast_1d(check_array("Omega", Omega, ndim=(0, 1))).astype(float)
        if np.any(W <= 0):
            raise ValueError("`Omega` must be > 0.")
        F = check_real("F", F)
        e, k = self.eps, F / (2 * self.omega0)
        nu = W - self.omega0
        free = ~np.asarray(self.locked(W, F), bool)
        if not free.any():
            return float(1.0) if np.ndim(Omega) == 0 else np.ones(W.size)
        rate = max(e, float(np.max(np.abs(nu))), abs(k))
        h = 0.2 / rate if dt is None else check_real("dt", dt, 0, low_open=True)
        if t_record is None:
            t_record = max(100 / e, 20 * 2 * math.pi / float(np.max(np.abs(nu[free]))))
        t_record = check_real("t_record", t_record, 0, low_open=True)
        n_w, n_r = int(math.ceil(20 / e / h)), int(math.ceil(t_record / h))
        if (n_w + n_r) * W.size > 5e7:
            raise ValueError(f"`t_record` = {t_record:g} with `dt` = {h:g} needs "
                             f"{(n_w + n_r) * W.size:.3g} steps: shorten it or enlarge dt.")

        def rhs(a, phi):
            return e * a / 2 * (1 - a * a / 4) - k * np.sin(phi), -nu - k * np.cos(phi) / a

        a, phi = np.full(W.size, 2.0), np.zeros(W.size)
        phis = np.empty((n_r + 1, W.size))
        for i in range(n_w + n_r):
            k1 = rhs(a, phi)
            k2 = rhs(a + h / 2 * k1[0], phi + h / 2 * k1[1])
            k3 = rhs(a + h / 2 * k2[0], phi + h / 2 * k2[1])
            k4 = rhs(a + h * k3[0], phi + h * k3[1])
            a = a + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            phi = phi + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            if i >= n_w - 1:
                phis[i - n_w + 1] = phi
        d = phis - phis[0]
        cycles = np.floor(np.abs(d[-1]) / (2 * math.pi))
        rho = np.ones(W.size)
        for j in range(W.size):
            if cycles[j] < 1:
                continue                                   # no slip: locked
            target = 2 * math.pi * cycles[j]
            i = int(np.argmax(np.abs(d[:, j]) >= target))
            lo = abs(d[i - 1, j])
            t_hit = h * (i - 1 + (target - lo) / (abs(d[i, j]) - lo))
            rho[j] = 1.0 + math.copysign(target, d[-1, j]) / t_hit / W[j]
        rho = np.where(self.locked(W, F), 1.0, rho)
        return float(rho[0]) if np.ndim(Omega) == 0 else rho

    def plot(self, ax=None, values=None, **kwargs):
        """The locking boundary F(Omega)."""
        from .plotting import get_ax
        ax = get_ax(ax)
        W = np.linspace(self.omega0 * (1 - 2 * self.eps), self.omega0 * (1 + 2 * self.eps), 201) \
            if values is None else np.asarray(values, float)
        art = ax.plot(W, self.locking_boundary(W), **kwargs)
        ax.set_xlabel("forcing frequency Ω")
        ax.set_ylabel("forcing amplitude F")
        return art


def entrainment(eps, omega0=1.0):
    r"""First-order averaging of the forced van der Pol oscillator near :math:`\Omega =
    \omega_0` → :class:`Entrainment` (locked states, locking region in closed form).

    Parameters
    ----------
    eps : float
        Strength of the self-excitation (> 0, small).
    omega0 : float
        Linear natural frequency, rad/s (> 0).

    Examples
    --------
    >>> import nvlib as nv
    >>> ent = nv.entrainment(0.1)
    >>> round(ent.locking_boundary(1.0), 6), round(ent.locking_boundary(1.05), 6)
    (0.0, 0.158114)
    """
    eps = check_real("eps", eps, 0, low_open=True)
    omega0 = check_real("omega0", omega0, 0, low_open=True)
    return Entrainment(eps=eps, omega0=omega0)
