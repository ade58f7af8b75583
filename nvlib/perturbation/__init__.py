r"""Perturbation methods for weakly nonlinear oscillators (Module 3, lectures 11-22, 31-34).

``from nvlib.perturbation import ...`` (this package imports sympy; ``import nvlib`` does not
import it).  Every method takes an :class:`Oscillator`,

.. math:: \ddot u + \omega_0^2 u = F(u, \dot u, t; \varepsilon),

and returns a frozen result holding sympy expressions (LaTeX in a notebook), lambdified
numeric functions and ``.plot()``:

=====================================  ===============================================
function                               result
=====================================  ===============================================
:func:`straightforward_expansion`      u_0, u_1, ... and the secular terms
:func:`lindstedt_poincare`             omega(a), u(t) (a = initial displacement)
:func:`modified_lindstedt_poincare`    omega(a) uniformly valid in eps (Cheung et al.)
:func:`multiple_scales`                modulation equations (orders 1, 2), resonances,
                                       frequency response, stability, jump points
:func:`averaging`                      Krylov-Bogoliubov (order 1, also Coulomb and
                                       quadratic damping) and KBM (order 2)
:func:`normal_form`                    near-identity transformation, omega(a)
:func:`normal_form_hopf`               Hopf normal form, first Lyapunov coefficient
:func:`intrinsic_harmonic_balance`     intrinsic multiple-scale harmonic balance
                                       (Huseyin & Lin): limit cycles near a Hopf point
=====================================  ===============================================

Canonical symbols: ``u, v`` (velocity), ``t``, ``eps``, amplitude ``a``, phases ``beta``
(free: u = a cos(omega0 t + beta)) and ``gamma`` (resonant), detuning ``sigma``, forcing
frequency ``Omega``, ``Lambda`` (hard-forcing amplitude).  Derivations are cached per
oscillator (``functools.lru_cache``); results are immutable.
"""
from ._symbols import Lambda, Omega, a, beta, eps, gamma, omega, sigma, t, tau, u, v
from .oscillator import Forcing, Oscillator
from .slow_flow import ResponseCurve, SlowFlow, SteadyState
from ._algebra import NumericFunction
from .expansion import StraightforwardExpansion, straightforward_expansion
from .lindstedt import (LindstedtPoincare, ModifiedLindstedtPoincare, alpha_m,
                        lindstedt_poincare, modified_lindstedt_poincare)
from .multiple_scales import RESONANCES, MultipleScales, multiple_scales
from .averaging import Averaging, averaging
from .normal_forms import HopfNormalForm, NormalForm, mu, normal_form, normal_form_hopf
from .intrinsic_hb import IntrinsicHarmonicBalance, intrinsic_harmonic_balance, theta
from .internal_resonance import (EnergyExchange, InternalResonance, InternalResonanceResponse,
                                 SimulationCheck, harmonic_amplitude, internal_resonance)

__all__ = [
    "intrinsic_harmonic_balance", "IntrinsicHarmonicBalance", "theta",
    "Oscillator", "Forcing", "SlowFlow", "ResponseCurve", "SteadyState", "NumericFunction",
    "straightforward_expansion", "StraightforwardExpansion",
    "lindstedt_poincare", "LindstedtPoincare",
    "modified_lindstedt_poincare", "ModifiedLindstedtPoincare", "alpha_m",
    "multiple_scales", "MultipleScales", "RESONANCES",
    "averaging", "Averaging",
    "normal_form", "NormalForm", "normal_form_hopf", "HopfNormalForm", "mu",
    "u", "v", "t", "eps", "a", "beta", "gamma", "sigma", "Omega", "omega", "tau", "Lambda",
]
