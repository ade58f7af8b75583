"""A numerical test of linearity: homogeneity and additivity (lecture 1.1).

A system D x = f is linear when the response to alpha f1 is alpha x1 (homogeneity) and
the response to f1 + f2 is x1 + x2 (additivity).  :func:`check_superposition` integrates
the responses from rest and measures both defects.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validation import check_array, check_real, check_samples
from .results import Result
from .simulate import simulate
from .systems import System

__all__ = ["check_superposition", "SuperpositionTest"]


@dataclass(frozen=True, repr=False)
class SuperpositionTest(Result):
    """Result of :func:`check_superposition`.

    Attributes
    ----------
    t : ndarray
        Sample times.
    x1, x2, x12, x_alpha : ndarray
        Output (the observed state) for inputs f1, f2, f1 + f2 and alpha f1.
    additivity_error, homogeneity_error : float
        ``max abs(x12 - (x1 + x2)) / max abs(x12)`` and
        ``max abs(x_alpha - alpha x1) / max abs(x_alpha)``.
    threshold : float
        Defects below it count as numerical noise.
    is_linear : bool
        Both defects below ``threshold``.
    """

    t: np.ndarray
    x1: np.ndarray
    x2: np.ndarray
    x12: np.ndarray
    x_alpha: np.ndarray
    alpha: float
    additivity_error: float
    homogeneity_error: float
    threshold: float
    system_name: str

    @property
    def is_linear(self):
        return bool(self.additivity_error < self.threshold and self.homogeneity_error < self.threshold)

    @property
    def verdict(self):
        return "linear" if self.is_linear else "nonlinear"

    def __repr__(self):
        return (f"SuperpositionTest({self.system_name}: additivity error "
                f"{self.additivity_error:.2e}, homogeneity error {self.homogeneity_error:.2e}"
                f" -> {self.verdict})")

    def plot(self, ax=None):
        """Draw x(f1+f2) against x1 + x2 and the difference (scaled); returns lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        lines = ax.plot(self.t, self.x12, label="response to f1 + f2")
        lines += ax.plot(self.t, self.x1 + self.x2, "--", label="x1 + x2")
        diff = self.x12 - (self.x1 + self.x2)
        lines += ax.plot(self.t, diff, color="tab:red", lw=0.8, label="difference")
        ax.set_xlabel("t")
        ax.set_title(f"{self.system_name}: {self.verdict}")
        ax.legend(fontsize="small")
        return lines


def check_superposition(system, f1, f2, *, alpha=3.0, t_span=(0.0, 10.0), input_vector=None,
                        output=0, n_points=1001, rtol=1e-11, atol=1e-14, threshold=1e-6):
    """Test homogeneity and additivity of ``system`` driven by an input f(t).

    The input enters as x' = rule(t, x, p) + b f(t) with ``b = input_vector`` (default: 1
    in the last state, i.e. a force per unit mass on a second-order oscillator written
    as (x, v)).  Responses start from rest, as the linearity of an input-output map
    requires.

    Parameters
    ----------
    system : System
        The unforced system (its own forcing parameters should be zero).
    f1, f2 : callable
        Inputs f(t).
    alpha : float
        Scale factor of the homogeneity test (non-zero, not 1).
    threshold : float
        Relative defect below which the system is called linear; the integration
        tolerances make the noise floor about 1e-9.

    Returns
    -------
    SuperpositionTest

    Examples
    --------
    >>> import numpy as np, nvlib as nv
    >>> res = nv.check_superposition(nv.LinearSDOF(m=2, c=10, k=100),
    ...                              lambda t: 0.2 * np.cos(2 * t), lambda t: 0.5 * np.sin(2 * t),
    ...                              input_vector=[0, 0.5])
    >>> res.is_linear
    True
    """
    if not isinstance(system, System):
        raise ValueError("`system` must be an nvlib System.")
    for name, f in (("f1", f1), ("f2", f2)):
        if not callable(f):
            raise ValueError(f"`{name}` must be a callable f(t).")
    alpha = check_real("alpha", alpha)
    if alpha in (0.0, 1.0):
        raise ValueError("`alpha` must differ from 0 and 1 for a homogeneity test.")
    n = system.n_states
    b = np.eye(n)[-1] if input_vector is None else check_array("input_vector", input_vector, shape=(n,))
    out = system.state_index(output)
    threshold = check_real("threshold", threshold, 0, low_open=True)

    def driven(f):
        rule = system.rule
        return System(lambda t, x, p: np.asarray(rule(t, x, p), dtype=float) + b * f(t), system.states,
                      system.params, name=system.name)

    t_eval = np.linspace(*t_span, check_samples(n_points, "n_points", 2))
    x_rest = np.zeros(n)

    def response(f):
        traj = simulate(driven(f), x_rest, t_span, t_eval=t_eval, rtol=rtol, atol=atol)
        if not traj.success:
            raise RuntimeError(f"check_superposition: {traj.message}")
        return traj.x[out]

    x1 = response(f1)
    x2 = response(f2)
    x12 = response(lambda t: f1(t) + f2(t))
    xa = response(lambda t: alpha * f1(t))
    tiny = np.finfo(float).tiny
    add = float(np.abs(x12 - (x1 + x2)).max() / max(np.abs(x12).max(), tiny))
    hom = float(np.abs(xa - alpha * x1).max() / max(np.abs(xa).max(), tiny))
    return SuperpositionTest(t=t_eval, x1=x1, x2=x2, x12=x12, x_alpha=xa, alpha=alpha,
                             additivity_error=add, homogeneity_error=hom,
                             threshold=threshold, system_name=system.name)
