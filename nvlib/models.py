"""Ready-made models of the course.

Each model is a :class:`~nvlib.systems.Model`: construct it with keyword parameters
(validated against the table printed by ``Model.describe()``), derive variants with
``with_params``, and hand it to any analysis (``simulate``, ``find_fixed_point`` ...).

Equation numbers refer to the seed text of Module 1 (Dwivedy, *Nonlinear Vibrations*).
Rules are written with numpy operations on the unpacked states and return a tuple of
derivatives, so one source serves three uses: a single state for solve_ivp, a batch of
states of shape ``(n_states, N)`` for the numpy ensemble integrator, and scalar code that
numba compiles for the fast ensemble and tangent kernels (:mod:`nvlib._fast`).
Jacobians return nested tuples (rows) for the same reason.
"""
from __future__ import annotations

import math

import numpy as np

from .systems import Model, Param

__all__ = [
    "LinearSDOF", "TunedAbsorber", "DoublePendulum", "SpringPendulum", "Pendulum",
    "Duffing", "QuadraticCubicOscillator", "WeaklyForcedDuffing", "StronglyForcedDuffing",
    "MultiFrequencyDuffing", "Rayleigh", "VanDerPol", "Hill", "Mathieu", "DuffingMathieu", "Lorenz",
    "HopfLienard", "WeakFreeOscillator", "DecayLawOscillator", "ForcedVanDerPol",
    "HardForcedOscillator", "CubicTwoDOF", "StandardMathieu", "ParametricTwoDOF", "FroudePendulum",
    "COMMON_EQUATIONS",
]

_POS = dict(low=0.0, low_open=True)   # strictly positive
_NONNEG = dict(low=0.0)               # zero allowed


def _period(omega):
    return 2 * math.pi / omega if omega > 0 else None


# ---------------------------------------------------------------------------------------
# Linear oscillators (Module 1)
# ---------------------------------------------------------------------------------------
class LinearSDOF(Model):
    """Spring-mass-damper under a harmonic force, m x'' + c x' + k x = F sin(omega t).

    Eq. (1.1.14) of the seed; ``omega_n = sqrt(k/m)``, ``zeta = c / (2 sqrt(k m))``
    (Eq. 1.1.15).  States ``x`` (m) and ``v`` (m/s).

    Examples
    --------
    >>> sdof = LinearSDOF(m=1.0, c=2.0, k=100.0)
    >>> sdof.omega_n, sdof.zeta
    (10.0, 0.1)
    """

    states = ("x", "v")
    parameters = (
        Param("m", 1.0, **_POS, unit="kg", doc="mass"),
        Param("c", 0.0, **_NONNEG, unit="N s/m", doc="viscous damping coefficient"),
        Param("k", 1.0, **_POS, unit="N/m", doc="spring stiffness"),
        Param("F", 0.0, unit="N", doc="force amplitude"),
        Param("omega", 1.0, **_NONNEG, unit="rad/s", doc="forcing frequency"),
    )

    @staticmethod
    def rule(t, x, p):
        x, v = x
        return (v, (p.F * np.sin(p.omega * t) - p.c * v - p.k * x) / p.m)

    @staticmethod
    def jacobian_rule(t, x, p):
        return ((0.0, 1.0), (-p.k / p.m, -p.c / p.m))

    @classmethod
    def from_modal(cls, omega_n, zeta, m=1.0, F=0.0, omega=1.0):
        """Build from natural frequency (rad/s) and damping ratio instead of c and k."""
        omega_n = Param("omega_n", 1.0, **_POS).validate(omega_n)
        zeta = Param("zeta", 0.0, **_NONNEG).validate(zeta)
        m = cls._specs["m"].validate(m)
        return cls(m=m, k=m * omega_n**2, c=2 * zeta * m * omega_n, F=F, omega=omega)

    @property
    def omega_n(self):
        """Undamped natural frequency sqrt(k/m) in rad/s."""
        return math.sqrt(self.p.k / self.p.m)

    @property
    def zeta(self):
        """Damping ratio c / c_c with c_c = 2 m omega_n."""
        return self.p.c / (2 * math.sqrt(self.p.k * self.p.m))

    @property
    def period(self):
        return _period(self.p.omega) if self.p.F != 0 else None

    def energy(self, x):
        """Mechanical energy m v^2/2 + k x^2/2 in J (for states of shape (2, ...))."""
        q, v = np.asarray(x, dtype=float)
        return 0.5 * self.p.m * v**2 + 0.5 * self.p.k * q**2


class TunedAbsorber(Model):
    """Primary mass with a tuned vibration absorber (Eq. 1.2.15, Fig. 1.2.6b).

    .. math::
        m_1 x_1'' + c_1 x_1' + k_1 x_1 + c_2 (x_1' - x_2') + k_2 (x_1 - x_2)
            + k_3 (x_1 - x_2)^3 = F \\sin \\omega t \\\\
        m_2 x_2'' + c_2 (x_2' - x_1') + k_2 (x_2 - x_1) + k_3 (x_2 - x_1)^3 = 0

    ``k3`` is the cubic stiffness of the absorber spring (Exercise 2 of lecture 1.2); with
    ``k3 = 0`` the system is linear and :meth:`matrices` gives M, C, K.
    """

    states = ("x1", "v1", "x2", "v2")
    parameters = (
        Param("m1", 1.0, **_POS, unit="kg", doc="primary mass"),
        Param("k1", 1.0, **_POS, unit="N/m", doc="primary stiffness"),
        Param("c1", 0.0, **_NONNEG, unit="N s/m", doc="primary damping"),
        Param("m2", 0.2, **_POS, unit="kg", doc="absorber mass"),
        Param("k2", 0.2, **_POS, unit="N/m", doc="absorber stiffness"),
        Param("c2", 0.0, **_NONNEG, unit="N s/m", doc="absorber damping"),
        Param("k3", 0.0, unit="N/m^3", doc="cubic stiffness of the absorber spring"),
        Param("F", 0.0, unit="N", doc="force amplitude on the primary mass"),
        Param("omega", 1.0, **_NONNEG, unit="rad/s", doc="forcing frequency"),
    )

    @staticmethod
    def rule(t, x, p):
        x1, v1, x2, v2 = x
        stretch, rate = x1 - x2, v1 - v2
        coupling = p.k2 * stretch + p.k3 * stretch * stretch * stretch + p.c2 * rate
        a1 = (p.F * np.sin(p.omega * t) - p.k1 * x1 - p.c1 * v1 - coupling) / p.m1
        a2 = coupling / p.m2
        return (v1, a1, v2, a2)

    @property
    def period(self):
        return _period(self.p.omega) if self.p.F != 0 else None

    @property
    def mass_ratio(self):
        """m2 / m1."""
        return self.p.m2 / self.p.m1

    @property
    def absorber_frequency(self):
        """sqrt(k2/m2) in rad/s: the forcing frequency at which the primary mass stops."""
        return math.sqrt(self.p.k2 / self.p.m2)

    def matrices(self):
        """Linear mass, damping and stiffness matrices (M, C, K) of Eq. (1.2.15)."""
        p = self.p
        M = np.diag([p.m1, p.m2])
        C = np.array([[p.c1 + p.c2, -p.c2], [-p.c2, p.c2]])
        K = np.array([[p.k1 + p.k2, -p.k2], [-p.k2, p.k2]])
        return M, C, K


class Pendulum(Model):
    """Simple pendulum with viscous damping, theta'' + c theta' + (g/l) sin theta = 0.

    ``c`` is in 1/s (damping per unit inertia).  The energy per unit ``m l^2`` is
    ``omega'^2/2 + (g/l)(1 - cos theta)``.
    """

    states = ("theta", "omega")
    parameters = (
        Param("g", 9.81, **_POS, unit="m/s^2", doc="gravitational acceleration"),
        Param("l", 1.0, **_POS, unit="m", doc="length"),
        Param("c", 0.0, **_NONNEG, unit="1/s", doc="damping per unit inertia"),
    )

    @staticmethod
    def rule(t, x, p):
        th, om = x
        return (om, -p.c * om - p.g / p.l * np.sin(th))

    @staticmethod
    def jacobian_rule(t, x, p):
        return ((0.0, 1.0), (-p.g / p.l * np.cos(x[0]), -p.c))

    def energy(self, x):
        th, om = np.asarray(x, dtype=float)
        return 0.5 * om**2 + self.p.g / self.p.l * (1 - np.cos(th))


class DoublePendulum(Model):
    """Planar double pendulum of two point masses on massless rigid links (Fig. 1.2.8).

    States are the link angles from the vertical and their rates. The full nonlinear
    equations are solved for the accelerations at every step; :meth:`linearized_matrices`
    gives M and K about the hanging equilibrium, whose eigenvalues for equal masses and
    lengths are omega^2 = (g/l)(2 -/+ sqrt 2) (Eq. 1.2.21).
    """

    states = ("theta1", "omega1", "theta2", "omega2")
    parameters = (
        Param("m1", 1.0, **_POS, unit="kg", doc="upper mass"),
        Param("m2", 1.0, **_POS, unit="kg", doc="lower mass"),
        Param("l1", 1.0, **_POS, unit="m", doc="upper link length"),
        Param("l2", 1.0, **_POS, unit="m", doc="lower link length"),
        Param("g", 9.81, **_POS, unit="m/s^2", doc="gravitational acceleration"),
    )

    @staticmethod
    def rule(t, x, p):
        th1, om1, th2, om2 = x
        d = th1 - th2
        cd, sd = np.cos(d), np.sin(d)
        # Mass matrix [[a, b], [b, c]] and right-hand side (r1, r2) of the Lagrange equations
        a = (p.m1 + p.m2) * p.l1
        b = p.m2 * p.l2 * cd
        c = p.l2
        bb = p.l1 * cd
        r1 = -p.m2 * p.l2 * om2**2 * sd - (p.m1 + p.m2) * p.g * np.sin(th1)
        r2 = p.l1 * om1**2 * sd - p.g * np.sin(th2)
        det = a * c - b * bb
        al1 = (r1 * c - b * r2) / det
        al2 = (a * r2 - bb * r1) / det
        return (om1, al1, om2, al2)

    def linearized_matrices(self):
        """Mass and stiffness matrices of the small-angle equations M q'' + K q = 0."""
        p = self.p
        M = np.array([[(p.m1 + p.m2) * p.l1**2, p.m2 * p.l1 * p.l2],
                      [p.m2 * p.l1 * p.l2, p.m2 * p.l2**2]])
        K = np.diag([(p.m1 + p.m2) * p.g * p.l1, p.m2 * p.g * p.l2])
        return M, K

    def energy(self, x):
        """Total mechanical energy in J, zero in the hanging rest position."""
        th1, om1, th2, om2 = np.asarray(x, dtype=float)
        p = self.p
        T = (0.5 * (p.m1 + p.m2) * p.l1**2 * om1**2 + 0.5 * p.m2 * p.l2**2 * om2**2
             + p.m2 * p.l1 * p.l2 * om1 * om2 * np.cos(th1 - th2))
        V = (p.m1 + p.m2) * p.g * p.l1 * (1 - np.cos(th1)) + p.m2 * p.g * p.l2 * (1 - np.cos(th2))
        return T + V


class SpringPendulum(Model):
    """Planar spring (elastic) pendulum: a point mass on a linear spring of free length l0.

    States are the spring length r, its rate, the angle theta from the downward vertical
    and its rate.  Newton's law along and across the spring (lecture 05):

    .. math::

        \\ddot r = r\\dot\\theta^2 - \\frac{k}{m}(r - l_0) + g\\cos\\theta, \\qquad
        r\\ddot\\theta = -2\\dot r\\dot\\theta - g\\sin\\theta.

    The mass hangs at rest at the static length r0 = l0 + m g / k; small motions about it
    are a spring mode at omega_r = sqrt(k/m) and a swing mode at omega_theta = sqrt(g/r0),
    coupled by quadratic terms that exchange energy when omega_r = 2 omega_theta (2:1
    internal resonance).  :meth:`tuned` builds the pendulum for a given frequency ratio.

    Examples
    --------
    >>> pend = SpringPendulum.tuned(2.0, r0=1.0)
    >>> [round(w, 6) for w in pend.linear_frequencies]
    [6.264184, 3.132092]
    """

    states = ("r", "r_dot", "theta", "theta_dot")
    parameters = (
        Param("m", 1.0, **_POS, unit="kg", doc="mass"),
        Param("k", 39.24, **_POS, unit="N/m", doc="spring stiffness"),
        Param("l0", 0.75, **_POS, unit="m", doc="unstretched spring length"),
        Param("g", 9.81, **_POS, unit="m/s^2", doc="gravitational acceleration"),
    )

    @staticmethod
    def rule(t, x, p):
        r, vr, th, om = x
        ar = r * om * om - p.k / p.m * (r - p.l0) + p.g * np.cos(th)
        ath = -(2.0 * vr * om + p.g * np.sin(th)) / r
        return (vr, ar, om, ath)

    @classmethod
    def tuned(cls, ratio, r0=1.0, m=1.0, g=9.81):
        """Spring pendulum of static length ``r0`` whose omega_r / omega_theta is ``ratio``.

        k = ratio^2 m g / r0 and l0 = r0 - m g / k (needs ratio > 1 so that l0 > 0).
        """
        ratio = Param("ratio", 2.0, low=1.0, low_open=True).validate(ratio)
        r0 = Param("r0", 1.0, **_POS).validate(r0)
        k = ratio**2 * m * g / r0
        return cls(m=m, k=k, l0=r0 - m * g / k, g=g)

    @property
    def static_length(self):
        """r0 = l0 + m g / k (m), the length of the spring with the mass hanging at rest."""
        return self.p.l0 + self.p.m * self.p.g / self.p.k

    @property
    def linear_frequencies(self):
        """(omega_r, omega_theta) = (sqrt(k/m), sqrt(g/r0)) in rad/s."""
        return (math.sqrt(self.p.k / self.p.m), math.sqrt(self.p.g / self.static_length))

    def energy(self, x):
        """Total mechanical energy in J, zero at the static equilibrium (r0, 0)."""
        r, vr, th, om = np.asarray(x, dtype=float)
        p, r0 = self.p, self.static_length
        T = 0.5 * p.m * (vr**2 + r**2 * om**2)
        V = 0.5 * p.k * (r - p.l0)**2 - p.m * p.g * r * np.cos(th)
        return T + V - (0.5 * p.k * (r0 - p.l0)**2 - p.m * p.g * r0)

    def modal_energies(self, x):
        """Energies (E_r, E_theta) in J of the two linear modes about the static equilibrium.

        E_r = m r'^2/2 + k (r - r0)^2/2 and E_theta = m r0^2 theta'^2/2 + m g r0 theta^2/2;
        their sum equals :meth:`energy` up to the cubic coupling terms.
        """
        r, vr, th, om = np.asarray(x, dtype=float)
        p, r0 = self.p, self.static_length
        return (0.5 * p.m * vr**2 + 0.5 * p.k * (r - r0)**2,
                0.5 * p.m * r0**2 * om**2 + 0.5 * p.m * p.g * r0 * th**2)


# ---------------------------------------------------------------------------------------
# Commonly used nonlinear equations (Eqs. 1.3.7-1.3.15)
# ---------------------------------------------------------------------------------------
class Duffing(Model):
    """Duffing oscillator x'' + delta x' + alpha x + beta x^3 = gamma cos(omega t).

    The form used for forced response, chaos and basins (Moon; Guckenheimer & Holmes).
    ``alpha < 0, beta > 0`` gives the two-well (Moon-Holmes) oscillator with wells at
    ``x = +/- sqrt(-alpha/beta)``.

    Examples
    --------
    >>> two_well = Duffing(delta=0.25, alpha=-1.0, beta=1.0)
    >>> two_well.potential(1.0)
    -0.25
    """

    states = ("x", "v")
    parameters = (
        Param("delta", 0.0, **_NONNEG, doc="linear damping coefficient"),
        Param("alpha", 1.0, doc="linear stiffness (negative: two wells)"),
        Param("beta", 1.0, doc="cubic stiffness (positive: hardening)"),
        Param("gamma", 0.0, doc="forcing amplitude"),
        Param("omega", 1.0, **_NONNEG, doc="forcing frequency"),
    )

    @staticmethod
    def rule(t, x, p):
        x, v = x
        # x * x * x, not x**3: numpy's pow takes a slow path for negative bases (about 30x
        # slower on an ensemble), which dominated basins and orbit diagrams of two wells.
        return (v, p.gamma * np.cos(p.omega * t) - p.delta * v - p.alpha * x - p.beta * x * x * x)

    @staticmethod
    def jacobian_rule(t, x, p):
        return ((0.0, 1.0), (-p.alpha - 3 * p.beta * x[0] ** 2, -p.delta))

    @property
    def period(self):
        return _period(self.p.omega) if self.p.gamma != 0 else None

    def potential(self, x):
        """Potential energy per unit mass alpha x^2/2 + beta x^4/4."""
        x = np.asarray(x, dtype=float)
        return 0.5 * self.p.alpha * x**2 + 0.25 * self.p.beta * x**4

    def energy(self, x):
        q, v = np.asarray(x, dtype=float)
        return 0.5 * v**2 + self.potential(q)


class QuadraticCubicOscillator(Model):
    """Free oscillator with quadratic and cubic stiffness, Eq. (1.3.7).

    u'' + omega0^2 u + eps alpha2 u^2 + eps alpha3 u^3 = 0.
    """

    states = ("u", "v")
    parameters = (
        Param("omega0", 1.0, **_POS, unit="rad/s", doc="linear natural frequency"),
        Param("eps", 0.1, **_NONNEG, doc="bookkeeping (small) parameter"),
        Param("alpha2", 1.0, doc="quadratic coefficient"),
        Param("alpha3", 1.0, doc="cubic coefficient"),
    )

    @staticmethod
    def rule(t, x, p):
        u, v = x
        return (v, -p.omega0**2 * u - p.eps * (p.alpha2 * u * u + p.alpha3 * u * u * u))

    def potential(self, u):
        u = np.asarray(u, dtype=float)
        p = self.p
        return 0.5 * p.omega0**2 * u**2 + p.eps * (p.alpha2 * u**3 / 3 + p.alpha3 * u**4 / 4)

    def energy(self, x):
        u, v = np.asarray(x, dtype=float)
        return 0.5 * v**2 + self.potential(u)


_NAYFEH_DUFFING = (
    Param("omega_n", 1.0, **_POS, unit="rad/s", doc="linear natural frequency"),
    Param("eps", 0.1, **_NONNEG, doc="bookkeeping (small) parameter"),
    Param("zeta", 0.05, **_NONNEG, doc="damping ratio (scaled by eps)"),
    Param("alpha", 1.0, doc="cubic coefficient (scaled by eps)"),
    Param("f", 0.5, doc="forcing amplitude"),
    Param("Omega", 1.0, **_NONNEG, unit="rad/s", doc="forcing frequency"),
)


class WeaklyForcedDuffing(Model):
    """Damped Duffing oscillator with weak (soft) forcing, Eq. (1.3.8).

    x'' + omega_n^2 x + 2 eps zeta omega_n x' + eps alpha x^3 = eps f cos(Omega t).
    The forcing is of the same order as damping and nonlinearity: the ordering for primary
    resonance (Omega near omega_n).
    """

    states = ("x", "v")
    parameters = _NAYFEH_DUFFING
    forcing_scale = "eps"

    @staticmethod
    def rule(t, x, p):
        x, v = x
        acc = (-p.omega_n**2 * x - 2 * p.eps * p.zeta * p.omega_n * v - p.eps * p.alpha * x * x * x
               + p.eps * p.f * np.cos(p.Omega * t))
        return (v, acc)

    @property
    def period(self):
        return _period(self.p.Omega) if self.p.f != 0 else None


class StronglyForcedDuffing(Model):
    """Damped Duffing oscillator with strong (hard) forcing, Eq. (1.3.9).

    x'' + omega_n^2 x + 2 eps zeta omega_n x' + eps alpha x^3 = f cos(Omega t).
    The forcing is O(1): the ordering for super- and subharmonic resonances.
    """

    states = ("x", "v")
    parameters = _NAYFEH_DUFFING

    @staticmethod
    def rule(t, x, p):
        x, v = x
        acc = (-p.omega_n**2 * x - 2 * p.eps * p.zeta * p.omega_n * v - p.eps * p.alpha * x * x * x
               + p.f * np.cos(p.Omega * t))
        return (v, acc)

    @property
    def period(self):
        return _period(self.p.Omega) if self.p.f != 0 else None


class MultiFrequencyDuffing(Model):
    """Duffing oscillator under three harmonic forces, Eq. (1.3.10).

    x'' + omega_n^2 x + 2 eps zeta omega_n x' + eps alpha x^3 = sum_i f_i cos(Omega_i t).
    The response is periodic only when the Omega_i are commensurate, so ``period`` is
    ``None`` (treat the system as non-periodically forced).
    """

    states = ("x", "v")
    parameters = _NAYFEH_DUFFING[:4] + (
        Param("f1", 0.5, doc="first forcing amplitude"),
        Param("Omega1", 1.0, **_NONNEG, unit="rad/s", doc="first forcing frequency"),
        Param("f2", 0.3, doc="second forcing amplitude"),
        Param("Omega2", math.sqrt(2), **_NONNEG, unit="rad/s", doc="second forcing frequency"),
        Param("f3", 0.0, doc="third forcing amplitude"),
        Param("Omega3", 3.0, **_NONNEG, unit="rad/s", doc="third forcing frequency"),
    )

    @staticmethod
    def rule(t, x, p):
        x, v = x
        force = (p.f1 * np.cos(p.Omega1 * t) + p.f2 * np.cos(p.Omega2 * t)
                 + p.f3 * np.cos(p.Omega3 * t))
        acc = (-p.omega_n**2 * x - 2 * p.eps * p.zeta * p.omega_n * v - p.eps * p.alpha * x * x * x
               + force)
        return (v, acc)


class Rayleigh(Model):
    """Rayleigh oscillator as written in Eq. (1.3.11): u'' + omega0^2 u - eps(u' - u'^3) = 0.

    Self-excited: negative damping at small velocity, positive at large velocity, so the
    motion settles on a limit cycle (for omega0 = 1, amplitude 2/sqrt(3) as eps -> 0).
    """

    states = ("u", "v")
    parameters = (
        Param("omega0", 1.0, **_POS, unit="rad/s", doc="linear natural frequency"),
        Param("eps", 0.1, **_NONNEG, doc="strength of the self-excitation"),
    )

    @staticmethod
    def rule(t, x, p):
        u, v = x
        return (v, -p.omega0**2 * u + p.eps * (v - v * v * v))

    @staticmethod
    def jacobian_rule(t, x, p):
        return ((0.0, 1.0), (-p.omega0**2, p.eps * (1 - 3 * x[1] ** 2)))


class VanDerPol(Model):
    """van der Pol oscillator, Eq. (1.3.12): v'' + omega0^2 v = eps (1 - v^2) v'.

    For omega0 = 1 the limit cycle has amplitude -> 2 as eps -> 0.
    """

    states = ("x", "v")
    parameters = (
        Param("omega0", 1.0, **_POS, unit="rad/s", doc="linear natural frequency"),
        Param("eps", 0.1, **_NONNEG, doc="strength of the self-excitation"),
    )

    @staticmethod
    def rule(t, x, p):
        x, v = x
        return (v, -p.omega0**2 * x + p.eps * (1 - x**2) * v)

    @staticmethod
    def jacobian_rule(t, x, p):
        x_, v = x
        return ((0.0, 1.0), (-p.omega0**2 - 2 * p.eps * x_ * v, p.eps * (1 - x_**2)))


class ForcedVanDerPol(Model):
    """Forced van der Pol oscillator x'' - eps (1 - x^2) x' + omega0^2 x = F cos(Omega t).

    The self-excited oscillator of Eq. (1.3.12) driven harmonically: near Omega = omega0
    it entrains (locks to the forcing), outside the locking region the response is
    quasi-periodic (a torus), and for large ``eps`` and ``F`` the torus breaks down.
    ``F = 0`` is the free oscillator (then ``period`` is None, the system is autonomous).

    Examples
    --------
    >>> vdp = ForcedVanDerPol(eps=0.1, F=0.05, Omega=1.0)
    >>> round(vdp.period, 6)
    6.283185
    """

    states = ("x", "v")
    parameters = (
        Param("omega0", 1.0, **_POS, unit="rad/s", doc="linear natural frequency"),
        Param("eps", 0.1, **_NONNEG, doc="strength of the self-excitation"),
        Param("F", 0.0, doc="forcing amplitude (per unit mass)"),
        Param("Omega", 1.0, **_POS, unit="rad/s", doc="forcing frequency"),
    )

    @staticmethod
    def rule(t, x, p):
        x, v = x
        return (v, p.F * np.cos(p.Omega * t) - p.omega0**2 * x + p.eps * (1 - x * x) * v)

    @staticmethod
    def jacobian_rule(t, x, p):
        x_, v = x
        return ((0.0, 1.0), (-p.omega0**2 - 2 * p.eps * x_ * v, p.eps * (1 - x_ * x_)))

    @property
    def period(self):
        return _period(self.p.Omega) if self.p.F != 0 else None


class Hill(Model):
    """Hill's equation, Eq. (1.3.13): x'' + p(t) x = 0 with a periodic stiffness.

    Here p(t) = delta + eps1 cos(Omega t) + eps2 cos(2 Omega t), the first two harmonics of
    a general periodic coefficient; Mathieu's equation is the case eps2 = 0.
    """

    states = ("x", "v")
    parameters = (
        Param("delta", 1.0, doc="mean stiffness"),
        Param("eps1", 0.1, doc="amplitude of the first harmonic"),
        Param("eps2", 0.0, doc="amplitude of the second harmonic"),
        Param("Omega", 2.0, **_POS, unit="rad/s", doc="fundamental frequency of p(t)"),
    )

    @staticmethod
    def rule(t, x, p):
        x, v = x
        stiffness = p.delta + p.eps1 * np.cos(p.Omega * t) + p.eps2 * np.cos(2 * p.Omega * t)
        return (v, -stiffness * x)

    @staticmethod
    def jacobian_rule(t, x, p):
        stiffness = p.delta + p.eps1 * np.cos(p.Omega * t) + p.eps2 * np.cos(2 * p.Omega * t)
        return ((0.0, 1.0), (-stiffness, 0.0))

    @property
    def period(self):
        return _period(self.p.Omega)


class Mathieu(Model):
    """Mathieu's equation, Eq. (1.3.14): x'' + (omega_n^2 + 2 eps f cos(Omega t)) x = 0.

    Principal parametric resonance when Omega is near 2 omega_n.
    """

    states = ("x", "v")
    parameters = (
        Param("omega_n", 1.0, **_POS, unit="rad/s", doc="natural frequency"),
        Param("eps", 0.1, **_NONNEG, doc="small parameter"),
        Param("f", 1.0, doc="parametric amplitude"),
        Param("Omega", 2.0, **_POS, unit="rad/s", doc="parametric frequency"),
    )

    @staticmethod
    def rule(t, x, p):
        x, v = x
        return (v, -(p.omega_n**2 + 2 * p.eps * p.f * np.cos(p.Omega * t)) * x)

    @staticmethod
    def jacobian_rule(t, x, p):
        return ((0.0, 1.0), (-(p.omega_n**2 + 2 * p.eps * p.f * np.cos(p.Omega * t)), 0.0))

    @property
    def period(self):
        return _period(self.p.Omega)

    @classmethod
    def standard(cls, a=1.0, q=0.0, mu=0.0, gamma=0.0):
        r"""Mathieu's equation in the standard form, for any real ``a`` and ``q``.

        .. math:: y'' + 2\mu y' + (a - 2q\cos 2t)\,y + \gamma y^3 = 0

        (DLMF 28.2.1 with optional damping and cubic terms; period :math:`\pi`).  Returns a
        :class:`StandardMathieu`, whose ``a`` may be negative (the left part of the
        Ince-Strutt chart), which the form with ``omega_n > 0`` cannot hold.

        Examples
        --------
        >>> Mathieu.standard(a=-0.5, q=1.0).period
        3.141592653589793
        """
        return StandardMathieu(a=a, q=q, mu=mu, gamma=gamma)

    def standard_form(self):
        r"""``(a, q)`` of this equation in the standard form, with the time :math:`\tau = \Omega t/2`.

        x'' + (omega_n^2 + 2 eps f cos Omega t) x = 0 becomes
        :math:`y'' + (a - 2q\cos 2\tau)y = 0` with :math:`a = 4\omega_n^2/\Omega^2` and
        :math:`q = -4\varepsilon f/\Omega^2`.
        """
        p = self.p
        return 4.0 * p.omega_n**2 / p.Omega**2, -4.0 * p.eps * p.f / p.Omega**2


class DuffingMathieu(Model):
    """Mathieu equation with cubic stiffness and external forcing, Eq. (1.3.15).

    x'' + (omega_n^2 + 2 eps f1 cos(Omega1 t)) x + eps alpha x^3 = eps f2 cos(Omega2 t).
    """

    states = ("x", "v")
    parameters = (
        Param("omega_n", 1.0, **_POS, unit="rad/s", doc="natural frequency"),
        Param("eps", 0.1, **_NONNEG, doc="small parameter"),
        Param("f1", 1.0, doc="parametric amplitude"),
        Param("Omega1", 2.0, **_NONNEG, unit="rad/s", doc="parametric frequency"),
        Param("alpha", 1.0, doc="cubic coefficient"),
        Param("f2", 0.0, doc="external forcing amplitude"),
        Param("Omega2", 1.0, **_NONNEG, unit="rad/s", doc="external forcing frequency"),
    )

    @staticmethod
    def rule(t, x, p):
        x, v = x
        acc = (-(p.omega_n**2 + 2 * p.eps * p.f1 * np.cos(p.Omega1 * t)) * x
               - p.eps * p.alpha * x * x * x + p.eps * p.f2 * np.cos(p.Omega2 * t))
        return (v, acc)


class Lorenz(Model):
    """Lorenz system x' = sigma (y - x), y' = x (rho - z) - y, z' = x y - beta z.

    The classic test case of the Lyapunov tools: at sigma = 10, rho = 28, beta = 8/3 the
    spectrum is about (0.9056, 0, -14.5723) and always sums to -(sigma + 1 + beta).
    """

    states = ("x", "y", "z")
    parameters = (
        Param("sigma", 10.0, **_POS, doc="Prandtl number"),
        Param("rho", 28.0, **_NONNEG, doc="Rayleigh number ratio"),
        Param("beta", 8.0 / 3.0, **_POS, doc="geometric factor"),
    )

    @staticmethod
    def rule(t, x, p):
        x, y, z = x
        return (p.sigma * (y - x), x * (p.rho - z) - y, x * y - p.beta * z)

    @staticmethod
    def jacobian_rule(t, x, p):
        x, y, z = x
        return ((-p.sigma, p.sigma, 0.0), (p.rho - z, -1.0, -x), (y, x, -p.beta))


#: The commonly used equations of lecture 1.3 (Eqs. 1.3.7-1.3.15) with parameter values
#: and initial conditions that show their typical behaviour; used by the equation
#: selector widget.  Each entry: (model instance, initial state, duration in s).
COMMON_EQUATIONS = {
    "1.3.7  Duffing, quadratic + cubic (free)":
        (QuadraticCubicOscillator(omega0=1.0, eps=0.5, alpha2=0.5, alpha3=1.0), (1.0, 0.0), 40.0),
    "1.3.8  Duffing, weak forcing":
        (WeaklyForcedDuffing(eps=0.1, zeta=0.5, alpha=1.0, f=1.0, Omega=1.05), (0.0, 0.0), 150.0),
    "1.3.9  Duffing, strong forcing":
        (StronglyForcedDuffing(eps=0.1, zeta=0.5, alpha=1.0, f=2.0, Omega=3.0), (0.0, 0.0), 100.0),
    "1.3.10 Duffing, multi-frequency forcing":
        (MultiFrequencyDuffing(eps=0.1, zeta=0.5, alpha=1.0), (0.0, 0.0), 100.0),
    "1.3.11 Rayleigh":
        (Rayleigh(omega0=1.0, eps=0.2), (0.1, 0.0), 100.0),
    "1.3.12 van der Pol":
        (VanDerPol(omega0=1.0, eps=0.2), (0.1, 0.0), 100.0),
    "1.3.13 Hill":
        (Hill(delta=1.0, eps1=0.2, eps2=0.1, Omega=2.0), (0.1, 0.0), 100.0),
    "1.3.14 Mathieu":
        (Mathieu(omega_n=1.0, eps=0.1, f=1.0, Omega=2.0), (0.1, 0.0), 60.0),
    "1.3.15 Duffing-Mathieu, forced":
        (DuffingMathieu(omega_n=1.0, eps=0.1, f1=1.0, Omega1=2.0, alpha=1.0, f2=0.5, Omega2=1.0),
         (0.1, 0.0), 100.0),
}


# ---------------------------------------------------------------------------------------
# Free oscillators of the perturbation lectures (Module 3)
# ---------------------------------------------------------------------------------------
class HopfLienard(Model):
    """Liénard oscillator with a Hopf bifurcation at mu = 0: x'' - (mu + c x^2 - x^4) x' + x = 0.

    Lecture 19 (3.9).  States ``x`` and ``y = x'``.  The origin has the eigenvalues
    mu/2 +/- i sqrt(1 - mu^2/4): it loses stability at mu = 0 with omega = 1.  First-order
    averaging gives r' = r (mu/2 + c r^2/8 - r^4/16), so the limit cycles have the
    amplitudes r^2 = c +/- sqrt(c^2 + 8 mu) (the + root stable); for c < 0 and small mu > 0
    the cycle radius is 2 sqrt(mu/(-c)) to leading order (supercritical, first Lyapunov
    coefficient c/8), for c > 0 the bifurcation is subcritical and the quintic term -x^4 x'
    keeps the motion bounded.

    Examples
    --------
    >>> sys = HopfLienard(mu=0.05, c=-1.0)
    >>> sys.rhs(0.0, [1.0, 0.5])
    array([ 0.5  , -1.975])
    """

    states = ("x", "y")
    parameters = (
        Param("mu", 0.05, low=-1.0, high=1.0, doc="linear (negative) damping: bifurcation parameter"),
        Param("c", -1.0, low=-10.0, high=10.0, doc="cubic damping coefficient (c < 0 supercritical)"),
    )

    @staticmethod
    def rule(t, x, p):
        x_, y_ = x
        return (y_, -x_ + (p.mu + p.c * x_ * x_ - x_ * x_ * x_ * x_) * y_)

    @staticmethod
    def jacobian_rule(t, x, p):
        x_, y_ = x
        return ((0.0, 1.0), (-1.0 + (2 * p.c * x_ - 4 * x_ * x_ * x_) * y_,
                             p.mu + p.c * x_ * x_ - x_ * x_ * x_ * x_))

    def cycle_amplitudes(self):
        """Limit-cycle amplitudes of first-order averaging, r^2 = c +/- sqrt(c^2 + 8 mu).

        Returns ``(stable, unstable)``: each an amplitude or NaN when that cycle does not
        exist.
        """
        mu, c = self.p.mu, self.p.c
        disc = c * c + 8 * mu
        if disc < 0:
            return float("nan"), float("nan")
        hi, lo = c + math.sqrt(disc), c - math.sqrt(disc)
        return (math.sqrt(hi) if hi > 0 else float("nan"),
                math.sqrt(lo) if lo > 0 else float("nan"))


class WeakFreeOscillator(Model):
    """Free weakly nonlinear oscillators of lecture 14 (3.4), one rule with switches.

    u'' + u = eps (-2 mu u' - k3 u^3 + cv (1 - u^2) u' + cr (u' - u'^3)):
    ``k3 = 1`` the damped Duffing, ``cv = 1`` van der Pol, ``cr = 1`` Rayleigh (Eq. 1.3.11),
    each with the added viscous damping 2 eps mu u' (omega0 = 1).  States ``u``, ``v = u'``.
    With k3 = cv = cr = 0 it is the damped linear oscillator, zeta = eps mu:
    u = a0 exp(-zeta t) (cos(omega_d t) + zeta/omega_d sin(omega_d t)) from (a0, 0),
    omega_d = sqrt(1 - zeta^2).

    Examples
    --------
    >>> WeakFreeOscillator(eps=0.1, mu=0.5, k3=1.0).rhs(0.0, [1.0, 0.0])
    array([ 0. , -1.1])
    """

    states = ("u", "v")
    parameters = (
        Param("eps", 0.1, **_NONNEG, doc="small parameter"),
        Param("mu", 0.0, **_NONNEG, doc="added viscous damping (2 eps mu u')"),
        Param("k3", 1.0, doc="cubic stiffness switch (Duffing)"),
        Param("cv", 0.0, doc="van der Pol switch"),
        Param("cr", 0.0, doc="Rayleigh switch"),
    )

    @staticmethod
    def rule(t, x, p):
        u_, v_ = x
        return (v_, -u_ + p.eps * (-2.0 * p.mu * v_ - p.k3 * u_ * u_ * u_
                                   + p.cv * (1.0 - u_ * u_) * v_ + p.cr * (v_ - v_ * v_ * v_)))

    @staticmethod
    def jacobian_rule(t, x, p):
        u_, v_ = x
        return ((0.0, 1.0),
                (-1.0 + p.eps * (-3.0 * p.k3 * u_ * u_ - 2.0 * p.cv * u_ * v_),
                 p.eps * (-2.0 * p.mu + p.cv * (1.0 - u_ * u_) + p.cr * (1.0 - 3.0 * v_ * v_))))


class DecayLawOscillator(Model):
    """Free oscillators of lecture 17 (3.7): the damping laws of averaging, one rule.

    u'' + u = eps (-2 kv u' - kq u' abs(u') - kc sign(u') + kp (1 - u^2) u') (omega0 = 1):
    viscous (kv), quadratic (kq), Coulomb friction (kc) and van der Pol (kp).  States
    ``u``, ``v = u'``.  First-order averaging gives the amplitude laws a0 exp(-eps kv t),
    a0 / (1 + 4 eps kq a0 t / (3 pi)), a0 - 2 eps kc t / pi and, for kp = 1,
    2 / sqrt(1 + (4/a0^2 - 1) exp(-eps t)).  Coulomb friction alone is solvable exactly:
    each half-cycle lasts pi and lowers the turning-point amplitude by 2 eps kc (4F/k per
    cycle); the motion sticks at the first turning point with abs(u) <= eps kc (F/k).
    Lecture 33: :meth:`averaged_amplitude` (the three laws of averaging),
    :meth:`free_decay` (exact viscous and Coulomb records), :meth:`coulomb_sticking` (when
    and where dry friction sticks, with a static level F_s >= F); simulate dry friction
    with sticking by ``nv.simulate(..., static_friction=F_s)``.

    Examples
    --------
    >>> DecayLawOscillator(eps=0.1, kv=0.0, kc=1.0).rhs(0.0, [1.0, 0.5])
    array([ 0.5, -1.1])
    """

    states = ("u", "v")
    parameters = (
        Param("eps", 0.1, **_NONNEG, doc="small parameter"),
        Param("kv", 1.0, **_NONNEG, doc="viscous damping coefficient (2 eps kv u')"),
        Param("kq", 0.0, **_NONNEG, doc="quadratic damping coefficient"),
        Param("kc", 0.0, **_NONNEG, doc="Coulomb friction force (per unit mass, / eps)"),
        Param("kp", 0.0, doc="van der Pol self-excitation"),
    )

    @staticmethod
    def rule(t, x, p):
        u_, v_ = x
        return (v_, -u_ + p.eps * (-2.0 * p.kv * v_ - p.kq * v_ * np.abs(v_)
                                   - p.kc * np.sign(v_) + p.kp * (1.0 - u_ * u_) * v_))

    def _single_law(self):
        p = self.p
        active = [name for name in ("kv", "kq", "kc") if getattr(p, name) != 0.0]
        if len(active) != 1 or p.kp != 0.0 or p.eps == 0.0:
            raise ValueError("a closed-form decay law needs exactly one of `kv`, `kq`, `kc` "
                             f"non-zero, `kp` = 0 and `eps` > 0; got kv={p.kv:g}, kq={p.kq:g}, "
                             f"kc={p.kc:g}, kp={p.kp:g}, eps={p.eps:g}.")
        return active[0]

    def averaged_amplitude(self, t, a0):
        """Amplitude a(t) of first-order averaging for the one active damping law.

        da/dt = -eps kv a (viscous: a0 exp(-eps kv t)), -4 eps kq a^2 / (3 pi) (quadratic:
        a0 / (1 + 4 eps kq a0 t / (3 pi))) or -2 eps kc / pi (Coulomb: a0 - 2 eps kc t / pi,
        clipped at 0).  Exactly one of ``kv``, ``kq``, ``kc`` must be non-zero and kp = 0.

        Parameters
        ----------
        t : array_like
            Times >= 0 (the oscillator's time unit, omega0 = 1).
        a0 : float
            Initial amplitude > 0.

        Examples
        --------
        >>> round(float(DecayLawOscillator(eps=0.1, kv=0, kc=1).averaged_amplitude(5.0, 1.0)), 6)
        0.68169
        """
        from ._validation import check_real
        law = self._single_law()
        a0 = check_real("a0", a0, 0.0, low_open=True)
        t = np.asarray(t, dtype=float)
        if np.any(~np.isfinite(t)) or np.any(t < 0):
            raise ValueError("`t` must be finite times >= 0.")
        p = self.p
        if law == "kv":
            return a0 * np.exp(-p.eps * p.kv * t)
        if law == "kq":
            return a0 / (1.0 + 4.0 * p.eps * p.kq * a0 * t / (3.0 * math.pi))
        return np.maximum(a0 - 2.0 * p.eps * p.kc * t / math.pi, 0.0)

    def free_decay(self, t, a0, static_friction=None):
        """The free decay u(t) released from rest at u = a0, for the one active damping law.

        Exact closed forms where they exist: viscous, u = a0 e^(-z t) (cos wd t + z/wd sin
        wd t) with z = eps kv < 1, wd = sqrt(1 - z^2); Coulomb, half-cycles of cosines
        about the centres +-eps kc, u = c_n + (p_n - c_n) cos(t - n pi), p_n = (-1)^n (a0 -
        2 n eps kc), c_n = sign(p_n) eps kc, until the mass sticks (see
        :meth:`coulomb_sticking`).  Quadratic damping has none: it is integrated by
        :func:`nvlib.simulate` (rtol 1e-10).

        Parameters
        ----------
        t : array_like, shape (n,)
            Increasing times >= 0.
        a0 : float
            Initial displacement (released with u' = 0).
        static_friction : float, optional
            Coulomb only: the static level (>= eps kc; default eps kc).

        Examples
        --------
        >>> m = DecayLawOscillator(eps=0.1, kv=0, kc=1)
        >>> [round(float(u), 6) for u in m.free_decay([0.0, math.pi, 20.0], 1.0)]
        [1.0, -0.8, -0.0]
        """
        from ._validation import check_array, check_real
        law = self._single_law()
        a0 = check_real("a0", a0)
        t = check_array("t", t, ndim=1)
        if np.any(t < 0) or np.any(np.diff(t) < 0):
            raise ValueError("`t` must be increasing times >= 0.")
        p = self.p
        if law == "kv":
            z = p.eps * p.kv
            if z >= 1:
                raise ValueError(f"`kv` eps = {z:g} must be < 1 (underdamped) for free_decay.")
            wd = math.sqrt(1.0 - z * z)
            return a0 * np.exp(-z * t) * (np.cos(wd * t) + z / wd * np.sin(wd * t))
        if law == "kc":
            n_stick, _, u_stick = self.coulomb_sticking(a0, static_friction)
            kin = p.eps * p.kc
            n = np.minimum(np.floor(t / math.pi), n_stick).astype(int)
            pn = math.copysign(1.0, a0) * (-1.0) ** n * (abs(a0) - 2.0 * n * kin)
            cn = np.sign(pn) * kin
            u = cn + (pn - cn) * np.cos(t - n * math.pi)
            return np.where(t >= n_stick * math.pi, u_stick, u)
        from .simulate import simulate
        tr = simulate(self, [a0, 0.0], (0.0, float(t[-1])) if t[-1] > 0 else 1e-9,
                      t_eval=t, rtol=1e-10, atol=1e-12)
        return tr.x[0]

    def coulomb_sticking(self, a0, static_friction=None):
        """Exact Coulomb decay released from rest at u = a0: when and where the mass sticks.

        With kv = kq = kp = 0 each half-cycle lasts pi and lowers the turning-point
        amplitude by 2 eps kc (4F/k per cycle); the mass sticks at the first turning point
        inside the dead band abs(u) <= F_s/k, F_s = ``static_friction`` (default the
        kinetic level eps kc).  Returns ``(n_half, t_stuck, u_stuck)``: the number of half
        cycles, n = ceil((a0 - F_s) / (2 eps kc)) (0 when abs(a0) <= F_s), the time
        n pi and the position (-1)^n (a0 - 2 n eps kc).

        Examples
        --------
        >>> DecayLawOscillator(eps=0.1, kv=0, kc=1).coulomb_sticking(1.0)
        (5, 15.707963267948966, -0.0)
        """
        from ._validation import check_real
        if self._single_law() != "kc":
            raise ValueError("`coulomb_sticking` needs Coulomb friction alone (kv = kq = 0, kc > 0).")
        a0 = check_real("a0", a0)
        kin = self.p.eps * self.p.kc
        fs = kin if static_friction is None else check_real("static_friction", static_friction, kin)
        a = abs(a0)
        n = 0 if a <= fs else int(math.ceil((a - fs) / (2.0 * kin) - 1e-12))
        u = math.copysign(1.0, a0) * (-1.0) ** n * (a - 2.0 * n * kin)
        return n, n * math.pi, u


# --- Lecture 39: parametric excitation ---
class StandardMathieu(Model):
    r"""Mathieu's equation in the standard form, damped and with a cubic term (lecture 6.9).

    .. math:: y'' + 2\mu y' + (a - 2q\cos 2t)\,y + \gamma y^3 = 0

    ``a`` and ``q`` are any real numbers (DLMF 28.2.1; Ince-Strutt chart in the (q, a)
    plane); ``mu`` (1/s, time in units of half the excitation period over pi) is the
    viscous damping and ``gamma`` the cubic stiffness.  The coefficient has period
    :math:`\pi`.  ``Mathieu.standard(a, q)`` builds one.

    Examples
    --------
    >>> m = StandardMathieu(a=1.0, q=0.2)
    >>> m.rhs(0.0, [1.0, 0.0])
    array([ 0. , -0.6])
    """

    states = ("y", "v")
    parameters = (
        Param("a", 1.0, doc="characteristic parameter (mean stiffness), any real"),
        Param("q", 0.2, doc="parametric amplitude, any real"),
        Param("mu", 0.0, **_NONNEG, unit="1/s", doc="viscous damping (2 mu y')"),
        Param("gamma", 0.0, doc="cubic stiffness (gamma y^3)"),
    )

    @staticmethod
    def rule(t, x, p):
        y, v = x
        return (v, -2.0 * p.mu * v - (p.a - 2.0 * p.q * np.cos(2.0 * t)) * y
                - p.gamma * y * y * y)

    @staticmethod
    def jacobian_rule(t, x, p):
        y, v = x
        return ((0.0, 1.0),
                (-(p.a - 2.0 * p.q * np.cos(2.0 * t)) - 3.0 * p.gamma * y * y, -2.0 * p.mu))

    @property
    def period(self):
        return math.pi


# --- Lecture 40: sandwich beam under a periodic axial load ---
class ParametricTwoDOF(Model):
    r"""Two coupled Mathieu-Hill oscillators in the excitation's phase :math:`\tau = \Omega t`.

    .. math:: \ddot{\mathbf q} + \mathbf B\dot{\mathbf q}
              + (\mathbf A - \mathbf E\cos\Omega t)\,\mathbf q = 0

    (:math:`\mathbf A = \mathbf M^{-1}(\mathbf K - P_0\mathbf G)`,
    :math:`\mathbf B = \mathbf M^{-1}\mathbf C`, :math:`\mathbf E = P_1\mathbf M^{-1}\mathbf G`
    of a Galerkin model, e.g. :class:`nvlib.parametric.SandwichBeam`), written in
    :math:`\tau` so that the period is :math:`2\pi` whatever ``Omega``: with
    :math:`\mathbf v = d\mathbf q/d\tau`,
    :math:`d\mathbf v/d\tau = -\mathbf B\mathbf v/\Omega - (\mathbf A - \mathbf E\cos\tau)
    \mathbf q/\Omega^2`.  States ``q1, q2, v1, v2``; the multipliers are those of the
    equation in t (the scaling of v is a similarity).

    Examples
    --------
    >>> ParametricTwoDOF(a11=1.0, a22=4.0, Omega=2.0).period
    6.283185307179586
    """

    states = ("q1", "q2", "v1", "v2")
    parameters = (
        Param("a11", 1.0, unit="1/s^2", doc="stiffness matrix M^-1 (K - P0 G), entry 11"),
        Param("a12", 0.0, unit="1/s^2", doc="entry 12"),
        Param("a21", 0.0, unit="1/s^2", doc="entry 21"),
        Param("a22", 1.0, unit="1/s^2", doc="entry 22"),
        Param("b11", 0.0, unit="1/s", doc="damping matrix M^-1 C, entry 11"),
        Param("b12", 0.0, unit="1/s", doc="entry 12"),
        Param("b21", 0.0, unit="1/s", doc="entry 21"),
        Param("b22", 0.0, unit="1/s", doc="entry 22"),
        Param("e11", 0.0, unit="1/s^2", doc="parametric matrix P1 M^-1 G, entry 11"),
        Param("e12", 0.0, unit="1/s^2", doc="entry 12"),
        Param("e21", 0.0, unit="1/s^2", doc="entry 21"),
        Param("e22", 0.0, unit="1/s^2", doc="entry 22"),
        Param("Omega", 2.0, **_POS, unit="rad/s", doc="excitation frequency"),
    )

    @staticmethod
    def rule(t, x, p):
        q1, q2, v1, v2 = x
        c = np.cos(t)
        w = 1.0 / p.Omega
        w2 = w * w
        f1 = -(p.b11 * v1 + p.b12 * v2) * w - ((p.a11 - p.e11 * c) * q1 + (p.a12 - p.e12 * c) * q2) * w2
        f2 = -(p.b21 * v1 + p.b22 * v2) * w - ((p.a21 - p.e21 * c) * q1 + (p.a22 - p.e22 * c) * q2) * w2
        return (v1, v2, f1, f2)

    @staticmethod
    def jacobian_rule(t, x, p):
        c = np.cos(t)
        w = 1.0 / p.Omega
        w2 = w * w
        return ((0.0, 0.0, 1.0, 0.0), (0.0, 0.0, 0.0, 1.0),
                (-(p.a11 - p.e11 * c) * w2, -(p.a12 - p.e12 * c) * w2, -p.b11 * w, -p.b12 * w),
                (-(p.a21 - p.e21 * c) * w2, -(p.a22 - p.e22 * c) * w2, -p.b21 * w, -p.b22 * w))

    @property
    def period(self):
        return 2.0 * math.pi


# --- Lecture 38: MDOF nonlinear normal modes ---
class CubicTwoDOF(Model):
    r"""Two masses with linear and cubic springs to ground and between them (lecture 38).

    .. math::
        m_1\ddot x_1 + c_1\dot x_1 + k_1 x_1 + k_c (x_1 - x_2) + g_1 x_1^3
            + g_c (x_1 - x_2)^3 = 0 \\
        m_2\ddot x_2 + c_2\dot x_2 + k_2 x_2 + k_c (x_2 - x_1) + g_2 x_2^3
            + g_c (x_2 - x_1)^3 = 0

    The defaults are the classic system of Kerschen, Peeters, Golinval & Vakakis (2009,
    MSSP 23): :math:`\ddot x_1 + (2x_1 - x_2) + 0.5x_1^3 = 0`,
    :math:`\ddot x_2 + (2x_2 - x_1) = 0`, linear frequencies 1 and :math:`\sqrt3` rad/s.
    States ``(x1, v1, x2, v2)``; with ``c1 = c2 = 0`` the system is conservative with
    :meth:`energy`.

    Examples
    --------
    >>> sys2 = CubicTwoDOF()
    >>> sys2.rhs(0.0, [1.0, 0.0, 0.0, 0.0])
    array([ 0. , -2.5,  0. ,  1. ])
    """

    states = ("x1", "v1", "x2", "v2")
    parameters = (
        Param("m1", 1.0, **_POS, unit="kg", doc="mass 1"),
        Param("m2", 1.0, **_POS, unit="kg", doc="mass 2"),
        Param("k1", 1.0, **_NONNEG, unit="N/m", doc="grounding spring of mass 1"),
        Param("k2", 1.0, **_NONNEG, unit="N/m", doc="grounding spring of mass 2"),
        Param("kc", 1.0, **_NONNEG, unit="N/m", doc="coupling spring"),
        Param("g1", 0.5, unit="N/m^3", doc="cubic grounding spring of mass 1"),
        Param("g2", 0.0, unit="N/m^3", doc="cubic grounding spring of mass 2"),
        Param("gc", 0.0, unit="N/m^3", doc="cubic coupling spring"),
        Param("c1", 0.0, **_NONNEG, unit="N s/m", doc="damper to ground at mass 1"),
        Param("c2", 0.0, **_NONNEG, unit="N s/m", doc="damper to ground at mass 2"),
    )

    @staticmethod
    def rule(t, x, p):
        x1, v1, x2, v2 = x
        s = x1 - x2
        fc = p.kc * s + p.gc * s * s * s
        a1 = -(p.c1 * v1 + p.k1 * x1 + p.g1 * x1 * x1 * x1 + fc) / p.m1
        a2 = -(p.c2 * v2 + p.k2 * x2 + p.g2 * x2 * x2 * x2 - fc) / p.m2
        return (v1, a1, v2, a2)

    @staticmethod
    def jacobian_rule(t, x, p):
        x1, v1, x2, v2 = x
        s = x1 - x2
        dc = p.kc + 3.0 * p.gc * s * s
        return ((0.0, 1.0, 0.0, 0.0),
                (-(p.k1 + 3.0 * p.g1 * x1 * x1 + dc) / p.m1, -p.c1 / p.m1, dc / p.m1, 0.0),
                (0.0, 0.0, 0.0, 1.0),
                (dc / p.m2, 0.0, -(p.k2 + 3.0 * p.g2 * x2 * x2 + dc) / p.m2, -p.c2 / p.m2))

    def matrices(self):
        """Linear mass, damping and stiffness matrices (M, C, K)."""
        p = self.p
        M = np.diag([p.m1, p.m2])
        C = np.diag([p.c1, p.c2])
        K = np.array([[p.k1 + p.kc, -p.kc], [-p.kc, p.k2 + p.kc]])
        return M, C, K

    def energy(self, x):
        """Mechanical energy (kinetic + potential of all springs) in J, states (4, ...)."""
        p = self.p
        x1, v1, x2, v2 = np.asarray(x, dtype=float)
        s = x1 - x2
        return (0.5 * (p.m1 * v1**2 + p.m2 * v2**2)
                + 0.5 * (p.k1 * x1**2 + p.k2 * x2**2 + p.kc * s**2)
                + 0.25 * (p.g1 * x1**4 + p.g2 * x2**4 + p.gc * s**4))


# --- Lecture 36: non-resonant hard excitation ---
class HardForcedOscillator(Model):
    r"""Hard-forced oscillator with quadratic and cubic stiffness (lectures 36, 37).

    .. math:: \ddot x + 2\mu\dot x + \omega_0^2x + \alpha_2x^2 + \alpha_3x^3 = F\cos\Omega t

    with the forcing of order one (hard) and damping and nonlinearity small: the ordering
    of the super- and subharmonic resonances (Eq. 1.3.9 with ``eps`` absorbed;
    :func:`nvlib.hard_resonance` gives its multiple-scales slow flows).  ``alpha2 = 0`` is
    the Duffing oscillator of lecture 36.  States ``x``, ``v``.

    Examples
    --------
    >>> osc = HardForcedOscillator(mu=0.02, alpha3=0.2, F=4.0, Omega=3.2)
    >>> round(osc.period, 6)
    1.963495
    """

    states = ("x", "v")
    parameters = (
        Param("omega0", 1.0, **_POS, unit="rad/s", doc="linear natural frequency"),
        Param("mu", 0.02, **_NONNEG, unit="1/s", doc="damping (2 mu x')"),
        Param("alpha2", 0.0, doc="quadratic stiffness coefficient"),
        Param("alpha3", 0.1, doc="cubic stiffness coefficient"),
        Param("F", 1.0, doc="forcing amplitude (per unit mass)"),
        Param("Omega", 1.0, **_POS, unit="rad/s", doc="forcing frequency"),
    )

    @staticmethod
    def rule(t, x, p):
        x_, v = x
        return (v, p.F * np.cos(p.Omega * t) - 2.0 * p.mu * v - p.omega0**2 * x_
                - p.alpha2 * x_ * x_ - p.alpha3 * x_ * x_ * x_)

    @staticmethod
    def jacobian_rule(t, x, p):
        x_, v = x
        return ((0.0, 1.0), (-p.omega0**2 - 2.0 * p.alpha2 * x_ - 3.0 * p.alpha3 * x_ * x_,
                             -2.0 * p.mu))

    @property
    def period(self):
        return _period(self.p.Omega) if self.p.F != 0 else None


# --- Lecture 34: negative damping ---
class FroudePendulum(Model):
    """Pendulum with negative linear and positive quadratic damping (a Froude pendulum).

    theta'' - eps (1 - gamma abs(theta')) theta' + omega0^2 sin(theta) = 0: energy is fed
    in at small angular velocity (Froude's pendulum on a rotating shaft, friction falling
    with the sliding speed) and taken out by the quadratic term at large velocity, so the
    motion settles on a limit cycle.  First-order averaging on the linear orbit gives the
    amplitude 3 pi / (8 gamma omega0); the energy balance on the exact pendulum orbit
    corrects it for large swings (:func:`nvlib.froude_amplitude`).  States ``theta``
    (rad), ``omega`` (rad/s).

    Examples
    --------
    >>> FroudePendulum(eps=0.1, gamma=2.0).rhs(0.0, [0.0, 0.5])
    array([0.5, 0. ])
    """

    states = ("theta", "omega")
    parameters = (
        Param("omega0", 1.0, **_POS, unit="rad/s", doc="small-amplitude frequency"),
        Param("eps", 0.1, **_NONNEG, doc="strength of the negative linear damping"),
        Param("gamma", 2.0, **_NONNEG, unit="s/rad", doc="quadratic damping / linear"),
    )

    @staticmethod
    def rule(t, x, p):
        th, om = x
        return (om, p.eps * (1.0 - p.gamma * np.abs(om)) * om - p.omega0 * p.omega0 * np.sin(th))
