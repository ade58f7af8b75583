"""The system abstraction every analysis in nvlib accepts.

A :class:`System` is an immutable description of a first-order ODE

.. math:: \\dot{\\mathbf x} = \\mathbf f(t, \\mathbf x, \\mathbf p)

with named states, named parameters validated on construction, an optional analytic
Jacobian and (for periodically forced systems) a forcing period.  Ready-made models in
:mod:`nvlib.models` are subclasses of :class:`Model`, which adds a table of parameter
specifications (default, allowed range, unit).

Rules follow one signature everywhere, ``rule(t, x, p)``, with ``t`` present even when
unused, and start by unpacking: ``x, v = x`` and ``p.k``/``p.m`` (``p`` is a named tuple).
Write rules with numpy operations only so that they also accept a state of shape
``(n_states, N)`` -- an ensemble of N states -- which the ensemble integrator relies on.
"""
from __future__ import annotations

import copy
import math
from collections import namedtuple
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ._validation import check_real, check_state

__all__ = ["Param", "System", "Model", "numerical_jacobian"]


@dataclass(frozen=True)
class Param:
    """Specification of one model parameter.

    Parameters
    ----------
    name : str
        Identifier used as keyword, e.g. ``"zeta"``.
    default : float
        Value used when the parameter is not given.
    low, high : float
        Allowed range; ``low_open``/``high_open`` make the bounds strict.
    unit : str
        Physical unit shown in ``describe()`` ("kg", "N/m", "rad/s", "-" for ratios).
    doc : str
        One-line meaning of the parameter.
    """

    name: str
    default: float
    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    high_open: bool = False
    unit: str = "-"
    doc: str = ""

    def validate(self, value):
        """Return ``value`` as float or raise ``ValueError`` naming the parameter."""
        return check_real(self.name, value, self.low, self.high,
                          low_open=self.low_open, high_open=self.high_open)

    def validate_array(self, values, name=None):
        """Check every value of a per-member sweep (``params=`` of an ensemble) against the
        same range; returns a float array.  ``name`` is the argument named in the error
        (default: the parameter's name)."""
        name = name or self.name
        arr = np.asarray(values)
        if arr.dtype.kind not in "iuf":
            raise ValueError(f"`{name}` must hold real numbers, got dtype {arr.dtype} "
                             f"({values!r:.60}).")
        arr = arr.astype(float)
        lo = arr <= self.low if self.low_open else arr < self.low
        hi = arr >= self.high if self.high_open else arr > self.high
        bad = ~np.isfinite(arr) | lo | hi
        if bad.any():
            k = int(np.flatnonzero(bad.ravel())[0])
            check_real(f"{name}[{k}]", float(arr.ravel()[k]), self.low, self.high,
                       low_open=self.low_open, high_open=self.high_open)
        return arr


@lru_cache(maxsize=None)
def _params_type(names):
    """The named tuple class of a parameter set, one per tuple of names.

    Its ``__qualname__`` is unique and it is registered in this module, so that the class
    pickles by reference: the on-disk kernel cache of :mod:`nvlib._fast` stores compiled
    signatures that name it.  ``repr`` still reads ``Params(...)``.
    """
    cls = namedtuple("Params", names) if names else namedtuple("Params", [])
    cls.__qualname__ = _PARAMS_PREFIX + "__".join(names)
    cls.__module__ = __name__
    globals()[cls.__qualname__] = cls
    return cls


_PARAMS_PREFIX = "_Params__"


def __getattr__(name):
    """Recreate a parameter class from its qualified name (when unpickling in a process
    that has not built it yet): ``_Params__delta__alpha`` -> fields ("delta", "alpha")."""
    if name.startswith(_PARAMS_PREFIX):
        rest = name[len(_PARAMS_PREFIX):]
        return _params_type(tuple(rest.split("__")) if rest else ())
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def numerical_jacobian(rule, t, x, p, rel_step=None):
    """Central-difference Jacobian ``d rule / d x`` at one state.

    Written by hand (rather than :func:`scipy.differentiate.jacobian`) because user rules
    need not be vectorised; with a step of ``eps**(1/3)`` the error is about ``1e-10``
    relative, ample for classifying fixed points.
    """
    x = np.asarray(x, dtype=float)
    h = (rel_step or np.finfo(float).eps ** (1 / 3)) * np.maximum(1.0, np.abs(x))
    columns = []
    for j in range(x.size):
        e = np.zeros_like(x)
        e[j] = h[j]
        fp = np.asarray(rule(t, x + e, p), dtype=float)
        fm = np.asarray(rule(t, x - e, p), dtype=float)
        columns.append((fp - fm) / (2 * h[j]))
    return np.column_stack(columns)


class System:
    """An immutable first-order system ``dx/dt = rule(t, x, p)``.

    Parameters
    ----------
    rule : callable
        ``rule(t, x, p) -> dx/dt`` with ``x`` of shape ``(n_states,)`` (or
        ``(n_states, N)`` for an ensemble) and ``p`` a named tuple of the parameters.
    states : sequence of str
        Names of the states, e.g. ``("x", "v")``.
    params : dict, optional
        Parameter values by name; each must be a finite real number.
    jacobian : callable, optional
        ``jacobian(t, x, p) -> (n_states, n_states)`` array. Without it
        :meth:`jacobian` uses central differences.
    name : str, optional
        Label used in ``repr`` and plot titles.
    specs : sequence of Param, optional
        Allowed ranges (and units, meanings) of some or all parameters: values outside are
        rejected by the constructor and by :meth:`with_params` with a ``ValueError``, and
        continuation stays inside them.  A spec for a parameter not in ``params`` adds it
        at its default.
    period : float or callable, optional
        Period in s of the explicit time dependence (forcing), or ``None`` if autonomous.
        A callable ``period(p)`` of the parameter tuple makes the period follow the
        parameters, e.g. ``lambda p: 2 * np.pi / p.omega``, so that ``with_params(omega=...)``
        (a frequency sweep) gets the right period.

    Examples
    --------
    >>> import nvlib as nv
    >>> def rule(t, x, p):
    ...     q, v = x
    ...     return np.array([v, -p.k * q])
    >>> sys = nv.System(rule, states=("q", "v"), params={"k": 4.0})
    >>> sys.rhs(0.0, [1.0, 0.0])
    array([ 0., -4.])
    >>> sys.with_params(k=9.0).params
    {'k': 9.0}
    """

    _specs: dict = {}

    def __init__(self, rule, states, params=None, *, jacobian=None, name=None, period=None,
                 specs=None):
        if not callable(rule):
            raise ValueError(f"`rule` must be callable as rule(t, x, p), got {rule!r}.")
        states = tuple(states)
        if not states or not all(isinstance(s, str) and s for s in states):
            raise ValueError("`states` must be a non-empty sequence of non-empty strings.")
        if len(set(states)) != len(states):
            raise ValueError(f"`states` must be unique, got {states}.")
        if jacobian is not None and not callable(jacobian):
            raise ValueError("`jacobian` must be callable as jacobian(t, x, p) or None.")
        params = dict(params or {})
        if specs is not None:
            specs = tuple(specs)
            if not all(isinstance(s, Param) for s in specs):
                raise ValueError("`specs` must be a sequence of nvlib Param objects.")
            object.__setattr__(self, "_specs", {**self._specs, **{s.name: s for s in specs}})
            for s in specs:
                params.setdefault(s.name, s.default)
        values = {key: self._validate_param(key, val) for key, val in params.items()}
        if period is None or callable(period):
            fixed_period = period
        else:
            fixed_period = check_real("period", period, 0, low_open=True)
        set_ = object.__setattr__
        set_(self, "rule", rule)
        set_(self, "states", states)
        set_(self, "_jacobian_rule", jacobian)
        set_(self, "name", name or type(self).__name__)
        set_(self, "_fixed_period", fixed_period)
        set_(self, "_values", values)
        set_(self, "p", _params_type(tuple(values))(**values))
        if callable(fixed_period):
            self.period  # noqa: B018 - validates the period at these parameters

    # -- pickling (process pools, cluster clients) ------------------------------------------
    def __getstate__(self):
        state = dict(self.__dict__)
        state.pop("p", None)          # a dynamically made named tuple: rebuilt on load
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        object.__setattr__(self, "p", _params_type(tuple(state["_values"]))(**state["_values"]))

    # -- immutability --------------------------------------------------------------------
    def __setattr__(self, key, value):
        raise AttributeError(
            f"{type(self).__name__} is immutable; use .with_params({key}=...) for a variant."
        )

    def _validate_param(self, key, value):
        spec = self._specs.get(key)
        if spec is not None:
            return spec.validate(value)
        if not isinstance(key, str) or not key.isidentifier():
            raise ValueError(f"Parameter names must be identifiers, got {key!r}.")
        return check_real(key, value)

    # -- basic properties ----------------------------------------------------------------
    @property
    def params(self):
        """Parameter values as a new ``dict`` (editing it does not change the system)."""
        return dict(self._values)

    @property
    def n_states(self):
        """Number of first-order states."""
        return len(self.states)

    @property
    def period(self):
        """Forcing period in s, or ``None`` for an autonomous system."""
        if callable(self._fixed_period):
            try:
                value = self._fixed_period(self.p)
            except (ValueError, ZeroDivisionError, FloatingPointError, TypeError) as err:
                value = f"undefined ({err})"
            try:
                return check_real("period", value, 0, low_open=True)
            except ValueError:
                raise ValueError(f"The forcing period of {self.name} at {self.params} is "
                                 f"{value!r}; it must be a finite number > 0.") from None
        return self._fixed_period

    @property
    def has_jacobian(self):
        """True when an analytic Jacobian was supplied."""
        return self._jacobian_rule is not None

    def jacobian_function(self):
        """The analytic Jacobian ``jacobian(t, x, p)`` given on construction, or ``None``.

        The raw rule (same signature as ``rule``), for code that builds its own integrators
        or compiled kernels; :meth:`jacobian` evaluates it (or central differences).
        """
        return self._jacobian_rule

    def param_spec(self, name):
        """The :class:`Param` (default, allowed range, unit) of parameter ``name``, or None
        when the parameter has no declared range (any finite real is accepted)."""
        self.check_param(name, "name")
        return self._specs.get(name)

    def check_param(self, param, name="param"):
        """Return ``param`` after checking it names one of the parameters.

        Raises
        ------
        ValueError
            Naming the argument ``name`` and listing the parameters.
        """
        if not isinstance(param, str) or param not in self._values:
            raise ValueError(f"Unknown parameter `{name}` = {param!r}; parameters are "
                             f"{tuple(self._values)}.")
        return param

    def state_index(self, name):
        """Index of state ``name`` (an ``int`` is returned unchanged after a range check)."""
        if isinstance(name, (int, np.integer)):
            if not -self.n_states <= name < self.n_states:
                raise ValueError(f"state index {name} out of range for {self.n_states} states.")
            return int(name) % self.n_states
        try:
            return self.states.index(name)
        except ValueError:
            raise ValueError(f"Unknown state {name!r}; states are {self.states}.") from None

    # -- evaluation ----------------------------------------------------------------------
    def rhs(self, t, x):
        """Evaluate ``dx/dt`` at time ``t`` (s) and state ``x``."""
        return np.asarray(self.rule(t, np.asarray(x, dtype=float), self.p), dtype=float)

    def jacobian(self, t, x):
        """Jacobian ``df/dx`` at ``(t, x)``: analytic if given, else central differences."""
        x = check_state("x", x, self.n_states, self.states)
        if self._jacobian_rule is not None:
            return np.asarray(self._jacobian_rule(t, x, self.p), dtype=float)
        return numerical_jacobian(self.rule, t, x, self.p)

    def check_rule(self, t, x, name="x0", *, finite=True):
        """Evaluate the rule once at ``(t, x)`` and check what it returns.

        Called by the integrators before they start, so that a rule that returns the wrong
        number of derivatives (which numpy would silently broadcast) or NaN at the start
        fails at once with a clear message instead of sending the solver into an endless
        step-size reduction.

        Returns
        -------
        ndarray, shape (n_states,)
            ``dx/dt`` at ``(t, x)``.

        Raises
        ------
        ValueError
            If the rule raises, returns a shape other than ``(n_states,)``, or (with
            ``finite=True``) a NaN/inf.
        """
        try:
            with np.errstate(all="ignore"):        # non-finite output is checked below
                f = self.rule(t, np.asarray(x, dtype=float), self.p)
            shape = np.shape(f) if isinstance(f, np.ndarray) else (len(f),)
            f = np.asarray(f, dtype=float)
        except Exception as exc:                   # noqa: BLE001 - re-raised with context
            raise ValueError(f"The rule of {self.name} failed at the initial state `{name}` "
                             f"(t = {t:g}): {type(exc).__name__}: {exc}") from exc
        if shape != (self.n_states,) or f.shape != (self.n_states,):
            raise ValueError(f"The rule of {self.name} must return {self.n_states} derivatives "
                             f"(one per state {self.states}), got shape {np.shape(f)} at "
                             f"`{name}`.")
        if finite and not np.all(np.isfinite(f)):
            raise ValueError(f"The rule of {self.name} is not finite at the initial state "
                             f"`{name}` = {np.asarray(x).tolist()} (t = {t:g}): dx/dt = "
                             f"{f.tolist()}. Check the rule and the parameters {self.params}.")
        return f

    def check_state(self, x, name="x0"):
        """Validate a state vector for this system and return it as a float array."""
        return check_state(name, x, self.n_states, self.states)

    # -- variants ------------------------------------------------------------------------
    def with_params(self, **changes):
        """Return a copy with some parameters changed (validated like the constructor).

        Raises
        ------
        ValueError
            For an unknown parameter name or a value outside its allowed range.
        """
        unknown = set(changes) - set(self._values)
        if unknown:
            raise ValueError(
                f"Unknown parameter(s) {sorted(unknown)} for {self.name}; "
                f"parameters are {tuple(self._values)}."
            )
        values = dict(self._values)
        values.update({k: self._validate_param(k, v) for k, v in changes.items()})
        self._check_consistency(values)
        new = copy.copy(self)
        object.__setattr__(new, "_values", values)
        object.__setattr__(new, "p", _params_type(tuple(values))(**values))
        if callable(self.__dict__.get("_fixed_period")):
            new.period  # noqa: B018 - validates the period at the new parameters
        return new

    def _check_consistency(self, values):
        """Hook for checks that involve several parameters (subclasses override)."""

    def __repr__(self):
        args = ", ".join(f"{k}={v:g}" for k, v in self._values.items())
        return f"{self.name}({args})"


class Model(System):
    """Base class of the ready-made models: named states and a table of :class:`Param`.

    Subclasses set the class attributes ``states`` (tuple of names) and ``parameters``
    (tuple of :class:`Param`) and define ``rule(t, x, p)`` as a staticmethod; optionally
    ``jacobian_rule(t, x, p)`` and a ``period`` property.  Construct with keywords::

        LinearSDOF(m=1.0, c=0.4, k=100.0)

    Unknown keywords raise ``ValueError`` instead of being ignored.
    """

    states: tuple = ()
    parameters: tuple = ()
    jacobian_rule = None

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        cls._specs = {spec.name: spec for spec in cls.parameters}

    def __init__(self, **params):
        if getattr(type(self), "rule", None) is None:
            raise TypeError(f"{type(self).__name__} must define a staticmethod rule(t, x, p).")
        unknown = set(params) - set(self._specs)
        if unknown:
            raise ValueError(
                f"Unknown parameter(s) {sorted(unknown)} for {type(self).__name__}; "
                f"parameters are {tuple(self._specs)}."
            )
        values = {name: spec.validate(params.get(name, spec.default))
                  for name, spec in self._specs.items()}
        self._check_consistency(values)
        jac = type(self).jacobian_rule
        super().__init__(type(self).rule, type(self).states, values, jacobian=jac,
                         name=type(self).__name__)

    @classmethod
    def describe(cls):
        """Table of the parameters: name, default, allowed range, unit and meaning."""
        from ._validation import _fmt_range
        lines = [f"{cls.__name__}: " + (cls.__doc__ or "").strip().splitlines()[0]]
        for s in cls.parameters:
            rng = _fmt_range(s.low, s.high, s.low_open, s.high_open)
            lines.append(f"  {s.name:<8} default {s.default:<8g} range {rng:<14} "
                         f"[{s.unit}]  {s.doc}")
        return "\n".join(lines)
