r"""The workbench: type an equation of motion, run every method of the course on it.

``nv.workbench`` is loaded lazily (it imports sympy).  Two steps:

* :func:`parse_equation` turns a typed equation of motion such as
  ``"x'' + 0.1 x' + x + 0.5 x^3 = 0.3 cos(W t)"`` into an :class:`Equation` (the sympy
  equation, its parameters, ``latex()``, ``system(params)`` -> :class:`~nvlib.System`,
  ``oscillator(params)`` -> :class:`~nvlib.perturbation.Oscillator`, ``classify``).
* :func:`analyze` runs what applies -- equilibria, multiple scales (or Lindstedt-Poincare
  for a free oscillator), multi-harmonic balance, simulated up/down sweeps, a Poincare
  section and the largest Lyapunov exponent -- and returns a :class:`WorkbenchAnalysis`
  whose ``plot`` draws them on the same axes.  A method that does not apply carries the
  reason instead of raising.

**Safety.**  The text is never handed to ``eval``, ``exec``, ``sympify`` or ``parse_expr``
(those evaluate Python).  A regular-expression lexer accepts only numbers (at most
:data:`MAX_DIGITS` digits, exponent at most :data:`MAX_EXPONENT`), the state and its first
two derivatives (``x'``, ``x''``, or ``ẋ``, ``ẍ``), the time, parameter names (letters and
digits, a letter first), ``+ - * / ^ ** ( ) =`` and the functions of :data:`FUNCTIONS`; a
recursive-descent parser builds the sympy expression from the tokens.  Anything else is a
``ValueError`` saying what was not understood and at which column.

Examples
--------
>>> import nvlib as nv
>>> eq = nv.workbench.parse_equation("x'' + 0.1 x' + x + 0.5 x^3 = 0.3 cos(W t)")
>>> eq.parameters
('W',)
>>> eq.classify({"W": 1.2}).forced
True
"""
from __future__ import annotations

import functools
import math
import re
import unicodedata
import time as _time
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from ._validation import progress_bar
from .results import Result

__all__ = ["parse_equation", "Equation", "Classification", "analyze", "WorkbenchAnalysis",
           "MethodOutcome", "FUNCTIONS", "HB_CONTINUATION", "MAX_LENGTH", "MAX_DIGITS", "MAX_EXPONENT"]

#: Longest accepted equation, in characters.
MAX_LENGTH = 400
#: Most digits in one number (mantissa).
MAX_DIGITS = 20
#: Largest |exponent| of a number literal (``1e300``) and of a numeric power (``x^64``).
MAX_EXPONENT = 300
_MAX_POWER = 64
#: Continuation steps of the workbench's harmonic-balance response curves.
HB_CONTINUATION = {"ds": 0.02, "ds_max": 0.08, "max_steps": 300}
_MAX_DEPTH = 40

#: The functions an equation may call, by the name typed.
FUNCTIONS = {"sin": sp.sin, "cos": sp.cos, "exp": sp.exp, "tanh": sp.tanh,
             "sign": sp.sign, "abs": sp.Abs, "sqrt": sp.sqrt}
_CONSTANTS = {"pi": sp.pi}
_KEYWORDS = {"lambda", "import", "def", "class", "for", "while", "if", "else", "and", "or",
             "not", "in", "is", "None", "True", "False", "return", "yield", "exec", "eval",
             "global", "with", "as", "from", "del", "pass", "try", "except", "raise"}
_MAX_NAME = 16

_TOKEN = re.compile(r"""
    (?P<space>\s+)
  | (?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
  | (?P<name>[A-Za-z][A-Za-z0-9]*)
  | (?P<dots>[\u0307\u0308])
  | (?P<prime>'+|′+|″)
  | (?P<op>\*\*|[-+*/^()=]|\u2212|\u00b7|\u00d7)
""", re.VERBOSE)


@dataclass(frozen=True)
class _Tok:
    kind: str
    text: str
    col: int          # 1-based column


def _fail(text, col, what):
    pointer = f"\n  {text}\n  {' ' * (col - 1)}^" if len(text) <= 120 else ""
    raise ValueError(f"`text`: {what} at column {col}.{pointer}")


def _lex(text, state, time):
    toks = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        col = pos + 1
        if m is None:
            ch = text[pos]
            if ch == "_":
                what = "names may not contain '_' (no Python names or dunders)"
            elif ch == ".":
                what = "'.' outside a number (no attribute access)"
            elif ch in "\"":
                what = "a string quote"
            elif ch in "[]{}":
                what = f"bracket {ch!r} (use round brackets)"
            elif ch in ",:;":
                what = f"{ch!r} (functions take one argument; no lambdas or statements)"
            else:
                what = f"character {ch!r} not understood"
            _fail(text, col, what)
        kind = m.lastgroup
        tok = m.group()
        pos = m.end()
        if kind == "space":
            continue
        if kind == "name":
            if pos < len(text) and text[pos] == "_":
                _fail(text, pos + 1, "names may not contain '_' (no Python names or dunders)")
            if len(tok) > _MAX_NAME:
                _fail(text, col, f"name {tok[:20]!r}... longer than {_MAX_NAME} characters")
            if tok in _KEYWORDS:
                _fail(text, col, f"Python keyword {tok!r} not allowed")
        if kind == "number":
            mant, _, exp = tok.lower().partition("e")
            if sum(c.isdigit() for c in mant) > MAX_DIGITS:
                _fail(text, col, f"number with more than {MAX_DIGITS} digits")
            if exp and (len(exp.lstrip("+-")) > 4 or abs(int(exp)) > MAX_EXPONENT):
                _fail(text, col, f"number exponent beyond ±{MAX_EXPONENT}")
            if pos < len(text) and text[pos] in "._":
                _fail(text, pos + 1, f"{text[pos]!r} after a number (no attribute access)")
        if kind == "op":
            tok = {"\u2212": "-", "\u00b7": "*", "\u00d7": "*"}.get(tok, tok)
        if kind == "prime":
            tok = "''" if tok == "″" else tok.replace("′", "'")
        toks.append(_Tok(kind, tok, col))
    toks.append(_Tok("end", "", len(text) + 1))
    return toks


class _Parser:
    """Recursive descent: equation := expr '=' expr; the usual precedences, implicit
    multiplication (``0.2 x'``, ``2(x - 1)``), right-associative powers."""

    def __init__(self, text, toks, symbols, time_name, state):
        self.text, self.toks, self.i = text, toks, 0
        self.sym = symbols            # {"x": x, "x'": v, "x''": a}
        self.state, self.time = state, time_name
        self.depth = 0
        self.params = {}

    @property
    def tok(self):
        return self.toks[self.i]

    def fail(self, what, tok=None):
        _fail(self.text, (tok or self.tok).col, what)

    def take(self):
        t = self.tok
        self.i += 1
        return t

    def equation(self):
        lhs = self.expr()
        if self.tok.text != "=":
            if self.tok.kind == "end":
                self.fail("no '=' found (an equation of motion needs one)")
            self.fail(f"{self.tok.text!r} not understood here")
        self.take()
        rhs = self.expr()
        if self.tok.text == "=":
            self.fail("a second '=' (one equation only)")
        if self.tok.kind != "end":
            self.fail(f"{self.tok.text!r} not understood here")
        return lhs, rhs

    def expr(self):
        self.depth += 1
        if self.depth > _MAX_DEPTH:
            self.fail(f"nesting deeper than {_MAX_DEPTH}")
        terms = [self.term()]
        while self.tok.text in "+-" and self.tok.kind == "op":
            op = self.take().text
            t = self.term()
            terms.append(t if op == "+" else -t)
        self.depth -= 1
        return sp.Add(*terms)

    def _starts_primary(self):
        t = self.tok
        return t.kind in ("number", "name") or t.text == "("

    def term(self):
        value = self.unary()
        while True:
            if self.tok.kind == "op" and self.tok.text in ("*", "/"):
                op = self.take().text
                rhs = self.unary()
                if op == "/":
                    if rhs == 0:
                        self.fail("division by zero", self.toks[self.i - 1])
                    rhs = 1 / rhs
                value = value * rhs
            elif self._starts_primary():            # implicit multiplication
                value = value * self.power()
            else:
                return value

    def unary(self):
        if self.tok.kind == "op" and self.tok.text in "+-":
            op = self.take().text
            self.depth += 1
            if self.depth > _MAX_DEPTH:
                self.fail(f"nesting deeper than {_MAX_DEPTH}")
            v = self.unary()
            self.depth -= 1
            return v if op == "+" else -v
        return self.power()

    def power(self):
        base_tok = self.tok
        base = self.primary()
        if self.tok.kind == "op" and self.tok.text in ("^", "**"):
            op_tok = self.take()
            self.depth += 1
            if self.depth > _MAX_DEPTH:
                self.fail(f"nesting deeper than {_MAX_DEPTH}")
            expo = self.unary()
            self.depth -= 1
            if expo.is_number:
                ev = complex(sp.N(expo))
                if ev.imag or abs(ev.real) > _MAX_POWER:
                    self.fail(f"power exponent {sp.N(expo, 6)} beyond ±{_MAX_POWER}", op_tok)
                if base.is_number:
                    b = complex(sp.N(base))
                    if b != 0 and abs(ev.real) * math.log10(abs(b)) > MAX_EXPONENT:
                        self.fail(f"a number beyond 1e{MAX_EXPONENT}", base_tok)
                    if b == 0 and ev.real < 0:
                        self.fail("division by zero (0 to a negative power)", op_tok)
            return sp.Pow(base, expo)
        return base

    def primary(self):
        t = self.tok
        if t.kind == "number":
            self.take()
            if re.fullmatch(r"\d+", t.text):
                return sp.Integer(int(t.text))
            value = float(t.text)
            if not math.isfinite(value):
                self.fail("a number that is not finite", t)
            return sp.Float(value)
        if t.text == "(":
            self.take()
            inner = self.expr()
            if self.tok.text != ")":
                self.fail("unbalanced bracket: ')' expected" if self.tok.kind == "end"
                          else f"unbalanced bracket: {self.tok.text!r} where ')' was expected")
            self.take()
            return inner
        if t.text == ")":
            self.fail("unbalanced bracket: ')' without '('")
        if t.kind == "name":
            self.take()
            name = t.text
            if name in FUNCTIONS:
                if self.tok.text != "(":
                    self.fail(f"function {name!r} needs its argument in brackets")
                self.take()
                arg = self.expr()
                if self.tok.text != ")":
                    self.fail("unbalanced bracket: ')' expected" if self.tok.kind == "end"
                              else f"{self.tok.text!r} where ')' closing {name}( was expected")
                self.take()
                return FUNCTIONS[name](arg)
            if self.tok.text == "(" and name not in (self.state, self.time):
                self.fail(f"unknown function {name!r} (allowed: {', '.join(FUNCTIONS)})", t)
            order = 0
            if self.tok.kind == "prime":
                order = len(self.take().text)
            elif self.tok.kind == "dots":
                order = 1 if self.take().text == "\u0307" else 2
            if name == self.state:
                if order > 2:
                    self.fail(f"derivative of order {order} of {name!r} (at most 2: "
                              f"{name}'' is the acceleration)", t)
                return self.sym[name + "'" * order]
            if order:
                self.fail(f"a derivative of {name!r}, which is not the state {self.state!r}", t)
            if name == self.time:
                return self.sym["__time__"]
            if name in _CONSTANTS:
                return _CONSTANTS[name]
            return self.params.setdefault(name, sp.Symbol(name, real=True))
        if t.kind == "end":
            self.fail("the expression ends too early")
        if t.kind == "prime":
            self.fail("a prime (') not after the state name")
        if t.kind == "dots":
            self.fail("a dot accent not after the state name")
        self.fail(f"{t.text!r} not understood here")


def _sample(expr, x, xs):
    """``expr`` evaluated at the points ``xs`` of ``x`` (finite), or None where it cannot be
    (a non-smooth term's derivative, a value that is not finite)."""
    try:
        f = sp.lambdify(x, expr, modules="numpy")
        with np.errstate(all="ignore"):
            vals = np.asarray(f(xs), dtype=float) + 0 * xs
    except Exception:
        return None
    return vals if np.all(np.isfinite(vals)) else None


def _num(expr):
    """float of a sympy number, nan when it is none (a symbol left, DiracDelta(0), zoo)."""
    try:
        val = complex(expr)
    except (TypeError, ValueError):
        return float("nan")
    return val.real if val.imag == 0 else float("nan")


def _degree_bound(expr):
    """An upper bound of the polynomial degree of ``expr`` after ``sympy.expand`` (which
    also expands function arguments), so that nested powers cannot blow up the expansion."""
    if expr.is_Atom:
        return 0 if expr.is_number else 1
    if expr.is_Add:
        return max(_degree_bound(a) for a in expr.args)
    if expr.is_Mul:
        return sum(_degree_bound(a) for a in expr.args)
    if expr.is_Pow:
        b, e = expr.args
        db = _degree_bound(b)
        if e.is_number:
            return abs(float(e)) * db if db else 0
        return max(db, _degree_bound(e)) * _MAX_POWER      # symbolic exponent: not expanded
    return max((_degree_bound(a) for a in expr.args), default=0)


def _is_polynomial(expr, *gens):
    try:
        return bool(expr.is_polynomial(*gens))
    except Exception:                       # pragma: no cover - defensive
        return False


@dataclass(frozen=True, repr=False)
class Classification(Result):
    """What kind of oscillator an :class:`Equation` is (see :meth:`Equation.classify`).

    ``forced`` (explicit time dependence), ``autonomous`` (its negation), ``polynomial``
    (the acceleration without the forcing is a polynomial in x, x'), ``omega0`` (the linear
    natural frequency, ``nan`` if x = 0 is not a centre of the linear part), ``forcing_frequency``
    (rad/s, or ``nan``), ``nonlinearity`` (largest |nonlinear restoring force| over
    |linear one| for |x| <= amplitude), ``weakly_nonlinear`` (``nonlinearity`` < 0.3 and
    damping below 0.3 omega0), ``self_excited`` (negative linear damping).
    """

    forced: bool
    polynomial: bool
    omega0: float
    forcing_frequency: float
    linear_damping: float
    nonlinearity: float
    weakly_nonlinear: bool
    self_excited: bool
    amplitude: float

    @property
    def autonomous(self):
        return not self.forced

    _no_plot_hint = "Plot the analysis instead: nv.workbench.analyze(...).plot()."

    def _repr_body(self):
        return str(self)

    def __str__(self):
        bits = ["forced" if self.forced else "free (autonomous)",
                "polynomial" if self.polynomial else "non-polynomial",
                ("weakly" if self.weakly_nonlinear else "strongly") +
                f" nonlinear at amplitude {self.amplitude:g} (ratio {self.nonlinearity:.2f})"]
        if self.self_excited:
            bits.append("self-excited")
        return ", ".join(bits)


class Equation:
    """A parsed equation of motion ``lhs = rhs`` of one state (see :func:`parse_equation`).

    Attributes
    ----------
    text : str
        As typed.
    state, time : str
        Names of the state and the time.
    lhs, rhs : sympy expressions
        In the symbols ``x``, ``v`` (velocity), ``a`` (acceleration) of :attr:`symbols`, the
        time and the parameters.
    acceleration : sympy expression
        ``x''`` solved from the equation, a function of x, v, t and the parameters.
    parameters : tuple of str
        Parameter names in order of appearance.
    forcing_frequency : sympy expression or None
        The ω of the cos/sin(ω t) forcing (a number or a parameter), None if free.
    """

    __slots__ = ("text", "state", "time", "lhs", "rhs", "acceleration", "parameters",
                 "symbols", "forcing_frequency")

    def __init__(self, text, state, time, lhs, rhs, acceleration, parameters, symbols,
                 forcing_frequency=None):
        # not a Result (like nvlib.mechanics.EquationsOfMotion): the equations, immutable
        for name, value in zip(self.__slots__, (text, state, time, lhs, rhs, acceleration,
                                                tuple(parameters), tuple(symbols),
                                                forcing_frequency)):
            object.__setattr__(self, name, value)

    def __setattr__(self, name, value):
        raise AttributeError(f"Equation is immutable; parse a new one instead of setting "
                             f"{name!r}.")

    def __reduce__(self):
        return (_parse_again, (self.text, self.state, self.time))

    def __hash__(self):
        return hash((self.text, self.state, self.time))

    def __eq__(self, other):
        return (isinstance(other, Equation) and (self.text, self.state, self.time)
                == (other.text, other.state, other.time))

    def __repr__(self):
        return f"Equation({self.text!r}; parameters {list(self.parameters)})"

    # -- display -------------------------------------------------------------------------
    def latex(self):
        """The equation as understood, in LaTeX (x' as a dot)."""
        x, v, a, t = self.symbols
        names = {v: rf"\dot{{{sp.latex(x)}}}", a: rf"\ddot{{{sp.latex(x)}}}"}
        return (sp.latex(self.lhs, symbol_names=names) + " = "
                + sp.latex(self.rhs, symbol_names=names))

    def _repr_latex_(self):
        return f"${self.latex()}$"

    # -- parameters ----------------------------------------------------------------------
    def param_values(self, params):
        """``params`` checked: a finite real value for every parameter, nothing else."""
        params = dict(params or {})
        unknown = set(params) - set(self.parameters)
        if unknown:
            raise ValueError(f"`params`: unknown parameter(s) {sorted(unknown)}; the equation "
                             f"has {list(self.parameters)}.")
        missing = [p for p in self.parameters if p not in params]
        if missing:
            raise ValueError(f"`params`: give a value for {missing}.")
        out = {}
        for k in self.parameters:
            try:
                val = float(params[k])
            except (TypeError, ValueError):
                raise ValueError(f"`params`: {k} must be a real number, got "
                                 f"{params[k]!r}.") from None
            if not math.isfinite(val):
                raise ValueError(f"`params`: {k} must be finite, got {val}.")
            out[k] = val
        return out

    @property
    def forcing_param(self):
        """Name of the forcing-frequency parameter of :meth:`system`: the typed parameter
        (e.g. ``"W"``), or ``"Omega"`` when the frequency was typed as a number; None if
        free."""
        w = self.forcing_frequency
        if w is None:
            return None
        if isinstance(w, sp.Symbol):
            return w.name
        name = "Omega"
        while name in self.parameters or name in (self.state, self.time):
            name += "f"
        return name

    def numeric_acceleration(self, values):
        """(acceleration with numbers for the parameters, forcing frequency as a symbol Ω
        or None, Ω's value)."""
        x, v, a, t = self.symbols
        acc = self.acceleration
        w = self.forcing_frequency
        Om = None
        if w is not None:
            Om = sp.Symbol(self.forcing_param, positive=True)
            acc = acc.subs(w * t, Om * t)          # cos(W t) -> cos(Omega t)
            w_val = float(w.subs({sp.Symbol(k, real=True): val for k, val in values.items()}))
        subs = {sp.Symbol(k, real=True): val for k, val in values.items()
                if Om is None or k != Om.name}
        return acc.subs(subs), Om, (w_val if w is not None else None)

    # -- the models ----------------------------------------------------------------------
    def system(self, params=None):
        """A :class:`~nvlib.System` with states ``(x, v)``: x' = v, v' = acceleration.

        The rule and Jacobian are generated by ``sympy.lambdify`` (numpy, tuple rule).  A
        forced equation gets ``period = 2 pi / Omega`` following the forcing-frequency
        parameter :attr:`forcing_param` (added, with the typed value, when the frequency was
        typed as a number), so frequency sweeps and harmonic balance sweep it.
        """
        return _system(self, tuple(sorted(self.param_values(params).items())))

    def oscillator(self, params=None):
        r"""The :class:`~nvlib.perturbation.Oscillator` ü + ω0² u = ε F(u, v, t), or a
        ``ValueError`` saying why the form does not allow one.

        The linear stiffness ω0² is the coefficient of x at the origin; everything else
        (damping, nonlinearity, forcing) is ordered at ε (evaluate at eps = 1).  Needs a
        polynomial acceleration (apart from the forcing) and ω0² > 0.
        """
        return _oscillator(self, tuple(sorted(self.param_values(params).items())))

    def classify(self, params=None, amplitude=1.0):
        """:class:`Classification` at the parameter values and a typical ``amplitude``."""
        amplitude = float(amplitude)
        if not (math.isfinite(amplitude) and amplitude > 0):
            raise ValueError(f"`amplitude` must be > 0, got {amplitude!r}.")
        return _classify(self, tuple(sorted(self.param_values(params).items())), amplitude)


def _parse_again(text, state, time):
    """Unpickle an :class:`Equation` by parsing its text again."""
    return parse_equation(text, state=state, time=time)


def parse_equation(text, *, state="x", time="t"):
    r"""Parse a typed equation of motion of one degree of freedom, safely.

    Parameters
    ----------
    text : str
        E.g. ``"x'' + 0.1 x' + x + 0.5 x^3 = 0.3 cos(W t)"``.  Derivatives as primes
        (``x'``, ``x''``) or dots (``ẋ``, ``ẍ``); ``^`` or ``**`` for powers; implicit
        multiplication (``0.2 (x^2 - 1) x'``); functions sin, cos, exp, tanh, sign, abs,
        sqrt; ``pi``; any other name (letters and digits) is a parameter.
    state, time : str
        Names of the state and the time.

    Returns
    -------
    Equation

    Raises
    ------
    ValueError
        Naming what was not understood and its column: characters outside the grammar
        (``_``, ``.`` outside a number, quotes, ``,``, ...), Python keywords, unknown
        functions, unbalanced brackets, derivatives of order > 2, numbers with more than
        :data:`MAX_DIGITS` digits or an exponent beyond :data:`MAX_EXPONENT`, numeric powers
        beyond 64, no or two ``=``, no state, no (or a nonlinear) second derivative.

    Examples
    --------
    >>> eq = parse_equation("x'' + 0.2 (x^2 - 1) x' + x = 0")
    >>> eq.acceleration
    -0.2*v_x*x**2 + 0.2*v_x - x
    >>> eq.classify(amplitude=2.0).self_excited
    True
    """
    if not isinstance(text, str):
        raise ValueError(f"`text` must be a string, got {type(text).__name__}.")
    for name, val in (("state", state), ("time", time)):
        if not (isinstance(val, str) and re.fullmatch(r"[A-Za-z][A-Za-z0-9]{0,15}", val)):
            raise ValueError(f"`{name}` must be a short name of letters and digits, got {val!r}.")
        if val in FUNCTIONS or val in _CONSTANTS or val in _KEYWORDS:
            raise ValueError(f"`{name}` may not be {val!r}.")
    if state == time:
        raise ValueError("`state` and `time` must differ.")
    if len(text) > MAX_LENGTH:
        raise ValueError(f"`text`: {len(text)} characters, longer than the {MAX_LENGTH} "
                         f"accepted.")
    if not text.strip():
        raise ValueError("`text`: empty equation.")
    x = sp.Symbol(state, real=True)
    v = sp.Symbol(f"v_{state}", real=True)
    a = sp.Symbol(f"a_{state}", real=True)
    t = sp.Symbol(time, real=True)
    text = unicodedata.normalize("NFD", text)        # ẍ -> x + combining diaeresis
    toks = _lex(text, state, time)
    parser = _Parser(text, toks, {state: x, state + "'": v, state + "''": a, "__time__": t},
                     time, state)
    lhs, rhs = parser.equation()
    bound = max(_degree_bound(lhs), _degree_bound(rhs))
    if bound > _MAX_POWER:
        raise ValueError(f"`text`: the expanded equation would have degree up to {bound:g}, "
                         f"more than {_MAX_POWER} (e.g. nested powers).")
    expr = sp.expand(lhs - rhs)
    if not expr.has(x, v, a):
        raise ValueError(f"`text`: no state {state!r} in the equation (type it as "
                         f"{state}, {state}', {state}'').")
    coeff = sp.diff(expr, a)
    if coeff == 0:
        raise ValueError(f"`text`: no second derivative {state}'' -- an equation of motion "
                         f"needs the acceleration.")
    if coeff.has(x, v, a, t):
        raise ValueError(f"`text`: {state}'' must enter linearly with a constant coefficient, "
                         f"got coefficient {coeff}.")
    if coeff.is_number and coeff == 0:                        # pragma: no cover
        raise ValueError(f"`text`: the coefficient of {state}'' is zero.")
    acc = sp.expand(-(expr - coeff * a) / coeff)
    params = tuple(parser.params)
    # the forcing frequency: the w of every cos/sin(w t) (one frequency only)
    w = None
    if acc.has(t):
        freqs = set()
        for f in acc.atoms(sp.sin, sp.cos):
            arg = f.args[0]
            if arg.has(t):
                ratio = sp.simplify(arg / t)
                if ratio.has(t, x, v):
                    freqs.add(None)
                else:
                    freqs.add(ratio)
        if len(freqs) == 1 and None not in freqs:
            w = freqs.pop()
            if not (w.is_number or isinstance(w, sp.Symbol)):
                w = None
        trig = {f: sp.Dummy() for f in acc.atoms(sp.sin, sp.cos) if f.args[0].has(t)}
        if w is not None and acc.subs(trig).has(t):
            w = None
        if w is None:
            raise ValueError("`text`: the time must enter as cos(w t) or sin(w t) of one "
                             "frequency w (a number or a parameter), e.g. 0.3 cos(W t).")
    return Equation(text, state, time, lhs, rhs, acc, params, (x, v, a, t), w)


# ---------------------------------------------------------------------------------------
# Cached builders (keyed on the equation + parameter values)
# ---------------------------------------------------------------------------------------
@functools.lru_cache(maxsize=64)
def _lambdified(eq):
    """(rule, jacobian, parameter names) generated once per equation -- the parameter
    values are arguments, so a slider move reuses the code (and its numba compilation)."""
    x, v, a, t = eq.symbols
    w = eq.forcing_frequency
    acc = eq.acceleration
    pnames = list(eq.parameters)
    if w is not None and not isinstance(w, sp.Symbol):
        pnames.append(eq.forcing_param)
    psyms = [sp.Symbol(n, real=True) for n in pnames]
    if w is not None:
        acc = acc.subs(w * t, sp.Symbol(eq.forcing_param, real=True) * t)
    args = (t, (x, v), tuple(psyms))
    zero = sp.Float(0.0) * x
    rule = sp.lambdify(args, (v, acc + zero), modules="numpy", cse=True)
    # sign/abs differentiate to DiracDelta: zero almost everywhere (the Jacobian of a
    # non-smooth term is taken away from its switching surface)
    dx, dv = (sp.diff(acc, s).replace(sp.DiracDelta, lambda *args: sp.S.Zero) for s in (x, v))
    jac = sp.lambdify(args, ((sp.Float(0.0) + zero, sp.Float(1.0) + zero),
                             (dx + zero, dv + zero)),
                      modules="numpy", cse=True)
    return _stable_names(rule), _stable_names(jac), pnames


def _stable_names(func):
    """``func`` (made by sympy's lambdify) recompiled with its argument names ``_Dummy_<n>``
    replaced by ``_arg0``, ``_arg1``, ...: sympy numbers its dummies with a process-wide
    counter, so the generated source -- and the on-disk numba kernel cache of
    :mod:`nvlib._fast`, keyed by it -- would otherwise depend on what the process did before
    (a kernel compiled again in every new session).  Unchanged if the source is not found."""
    import inspect
    import linecache
    import re
    try:
        src = inspect.getsource(func)
    except (OSError, TypeError):
        return func
    names = {}
    src = re.sub(r"\b_Dummy_\d+\b",
                 lambda m: names.setdefault(m.group(0), f"_arg{len(names)}"), src)
    _stable_names.count += 1
    filename = f"<nvlib workbench rule {_stable_names.count}>"
    linecache.cache[filename] = (len(src), None, src.splitlines(True), filename)
    namespace = dict(func.__globals__)
    exec(compile(src, filename, "exec"), namespace)
    return namespace[func.__name__]


_stable_names.count = 0


def _system(eq, items):
    from .systems import System
    values = dict(items)
    rule, jac, pnames = _lambdified(eq)
    w = eq.forcing_frequency
    params = dict(values)
    period = None
    if w is not None:
        if not isinstance(w, sp.Symbol):
            params[eq.forcing_param] = float(w)
        fp = eq.forcing_param
        if params[fp] <= 0:
            raise ValueError(f"`params`: the forcing frequency {fp} must be > 0, got "
                             f"{params[fp]}.")
        period = _Period(fp)
    params = {n: params[n] for n in pnames}
    return System(rule, (eq.state, f"{eq.state}_dot"), params, jacobian=jac,
                  name=eq.text, period=period)


class _Period:
    """period(p) = 2 pi / p.<forcing parameter> (picklable)."""

    def __init__(self, name):
        self.name = name

    def __call__(self, p):
        return 2 * np.pi / getattr(p, self.name)


def _split(eq, values):
    """(restoring force polynomial part g(x, v) without forcing, forcing f(t), Omega symbol,
    Omega value) with numbers substituted."""
    x, v, a, t = eq.symbols
    acc, Om, w_val = eq.numeric_acceleration(values)
    acc = sp.expand(acc)
    forcing = sp.Add(*[term for term in sp.Add.make_args(acc) if not term.has(x, v)])
    return sp.expand(acc - forcing), forcing, Om, w_val


@functools.lru_cache(maxsize=64)
def _classify(eq, items, amplitude):
    values = dict(items)
    x, v, a, t = eq.symbols
    g, forcing, Om, w_val = _split(eq, values)
    forced = Om is not None
    polynomial = _is_polynomial(g, x, v)
    k = -sp.diff(g, x).subs({x: 0, v: 0})
    c = -sp.diff(g, v).subs({x: 0, v: 0})
    k, c = _num(k), _num(c)
    omega0 = math.sqrt(k) if k > 0 else float("nan")
    # nonlinearity: largest |g(x, 0) + k x| / |k x| over 0 < |x| <= amplitude
    xs = np.linspace(-amplitude, amplitude, 201)
    xs = xs[xs != 0]
    nl = _sample(g.subs(v, 0) + k * x, x, xs)
    ratio = (float(np.max(np.abs(nl)) / (abs(k) * amplitude))
             if nl is not None and np.isfinite(k) and k != 0 else float("inf"))
    # damping terms depending on x (van der Pol): magnitude of the v-coefficient at |x| <= A
    cv = _sample(sp.diff(g, v).subs(v, 0), x, xs)
    cv = float(np.max(np.abs(cv))) if cv is not None else float("inf")
    weak = bool(np.isfinite(omega0) and ratio < 0.3 and cv < 0.3 * omega0)
    return Classification(forced=forced, polynomial=polynomial, omega0=omega0,
                          forcing_frequency=float(w_val) if forced else float("nan"),
                          linear_damping=c, nonlinearity=ratio, weakly_nonlinear=weak,
                          self_excited=bool(c < 0), amplitude=amplitude)


@functools.lru_cache(maxsize=64)
def _oscillator(eq, items):
    from .perturbation import Omega, Oscillator, eps, t as pt, u, v as pv
    values = dict(items)
    x, v, a, t = eq.symbols
    g, forcing, Om, w_val = _split(eq, values)
    if not _is_polynomial(g, x, v):
        raise ValueError("non-polynomial restoring force or damping: the perturbation "
                         "methods need a polynomial (expand it, e.g. sin x ~ x - x^3/6)")
    k = -sp.diff(g, x).subs({x: 0, v: 0})
    if not _num(k) > 0:
        raise ValueError(f"linear stiffness {k} is not positive: x = 0 is no centre, so "
                         "there is no ü + ω0² u form")
    rest = sp.expand(g + k * x + forcing)
    subs = {x: u, v: pv, t: pt}
    if Om is not None:
        subs[Om] = Omega
    rest = rest.subs(subs)
    k = sp.nsimplify(k) if abs(float(k) - round(float(k))) < 1e-12 else k
    return Oscillator(sp.sqrt(k), eps * rest, name=eq.text)


# ---------------------------------------------------------------------------------------
# The analysis
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class MethodOutcome(Result):
    """One method of a :class:`WorkbenchAnalysis`: its ``result`` or the ``reason`` it does
    not apply, and the wall time in s."""

    name: str
    result: object = None
    reason: str = ""
    seconds: float = 0.0
    note: str = ""

    @property
    def applies(self):
        return self.result is not None

    @property
    def success(self):
        return self.applies and bool(getattr(self.result, "success", True))

    @property
    def status(self):
        if not self.applies:
            return "not applicable"
        return getattr(self.result, "status", "completed")

    @property
    def message(self):
        return self.reason if not self.applies else getattr(self.result, "message", "")

    def plot(self, ax=None, **kwargs):
        """The method's own figure (its result's ``plot``); a method that did not apply, or
        whose result has no figure, raises ``NotImplementedError`` saying why."""
        if not self.applies:
            raise NotImplementedError(f"{self.name} did not apply: {self.reason}")
        if not hasattr(self.result, "plot"):
            raise NotImplementedError(f"{self.name}: {type(self.result).__name__} has no plot; "
                                      "plot the WorkbenchAnalysis instead.")
        return self.result.plot(ax=ax, **kwargs)

    def _repr_body(self):
        what = type(self.result).__name__ if self.applies else f"n/a: {self.reason[:80]}"
        return f"{self.name}: {what}, {self.seconds:.2f} s"


@dataclass(frozen=True, repr=False)
class WorkbenchAnalysis(Result):
    """Every method of the course that applies to a typed equation (see :func:`analyze`).

    Attributes
    ----------
    equation : Equation
    params : dict
    classification : Classification
    methods : dict
        ``{name: MethodOutcome}`` for "equilibria", "multiple scales",
        "harmonic balance" (and "harmonic balance (from high)"), "sweep up", "sweep down"
        (forced) or "simulation" (free), "poincare", "lyapunov", "basins".
    Omega_range : tuple or None
    Omega : float or None
        Forcing frequency of the Poincaré section and the Lyapunov exponent.
    agreement : dict
        Peak amplitude (forced) or limit-cycle / free-oscillation amplitude of each
        method that gives one; for a forced equation also ``"sweep up vs HB"`` and
        ``"sweep down vs HB"``: the largest relative distance of a simulated sweep point
        from the nearest stable harmonic-balance solution at its frequency.
    seconds : float
        Wall time of the call (cached parts cost nothing).
    """

    equation: Equation
    params: dict
    classification: Classification
    methods: dict
    Omega_range: tuple = None
    Omega: float = None
    agreement: dict = field(default_factory=dict)
    seconds: float = 0.0

    def __getitem__(self, name):
        return self.methods[name]

    def _repr_body(self):
        ok = [n for n, m in self.methods.items() if m.applies]
        return (f"{self.equation.text!r}: {len(ok)}/{len(self.methods)} methods apply, "
                f"{self.seconds:.2f} s")

    def summary(self):
        """A plain-text table: method, outcome or reason, time."""
        lines = [f"{self.equation.text}   [{self.classification}]"]
        for n, m in self.methods.items():
            what = (f"{m.status}" + (f" ({m.note})" if m.note else "") if m.applies
                    else f"n/a -- {m.reason}")
            lines.append(f"  {n:<20s} {what:<60s} {m.seconds:6.2f} s")
        if self.agreement:
            lines.append("  agreement: " + ", ".join(f"{k} {v:.4f}"
                                                       for k, v in self.agreement.items()))
        return "\n".join(lines)

    def plot(self, ax=None, **kwargs):
        """Response curves of every method on one axes (forced), or the Poincaré section
        and the amplitude agreement (free); returns the artists."""
        from .plotting import plot_branch
        if ax is None:
            import matplotlib.pyplot as plt
            _, ax = plt.subplots(figsize=(7, 4))
        artists = []
        m = self.methods
        if self.classification.forced:
            styles = {"multiple scales": dict(color="C0"), "harmonic balance": dict(color="C1"),
                      "harmonic balance (from high)": dict(color="C1"),
                      "sweep up": dict(color="C2", linestyle="none", marker="^", ms=4),
                      "sweep down": dict(color="C3", linestyle="none", marker="v", ms=4)}
            for name, style in styles.items():
                out = m.get(name)
                if out is None or not out.applies:
                    continue
                r = out.result
                if name == "multiple scales":
                    # every steady state at each frequency: points (stable and unstable
                    # states of one frequency are not one branch), in nvlib's branch style
                    vals, amp, st = r.values, r.amplitude, np.asarray(r.stable, dtype=bool)
                    artists += plot_branch(vals[st], amp[st], np.ones(st.sum(), bool), ax=ax,
                                           color="C0", label="multiple scales (stable)",
                                           marker=".", ms=3, linestyle="none")
                    artists += plot_branch(vals[~st], amp[~st], np.zeros((~st).sum(), bool),
                                           ax=ax, color="C0", label="multiple scales (unstable)",
                                           marker="x", ms=3, alpha=0.5, linestyle="none")
                elif name.startswith("harmonic balance"):
                    arts = r.plot(ax=ax, color="C1")
                    artists += list(arts) if arts is not None else []
                else:
                    style = dict(style)
                    artists += plot_branch(r.values, r.amplitude, r.stable, ax=ax,
                                           color=style.pop("color"), label=name, **style)
            if self.Omega is not None:
                artists.append(ax.axvline(self.Omega, color="0.6", lw=0.8, ls=":"))
            ax.set_xlabel(r"forcing frequency $\Omega$ (rad/s)")
            ax.set_ylabel("amplitude")
        else:
            p = m.get("poincare")
            if p is not None and p.applies:
                artists += ax.plot(p.result.x[0], p.result.x[1], ".", ms=2, label="Poincaré")
            out = m.get("simulation")
            if out is not None and out.applies:
                tr = out.result
                artists += ax.plot(tr.x[0], tr.x[1], lw=0.6, color="0.5", label="trajectory")
            ax.set_xlabel(self.equation.state)
            ax.set_ylabel(self.equation.state + "'")
        if self.agreement:
            txt = "\n".join(f"{k}: {v:.3f}" for k, v in self.agreement.items())
            artists.append(ax.text(0.02, 0.97, txt, transform=ax.transAxes, va="top",
                                   fontsize=8, family="monospace"))
        ax.legend(fontsize=7, loc="upper right")
        ax.set_title(f"${self.equation.latex()}$", fontsize=9)
        return artists


def _timed(name, fn):
    t0 = _time.perf_counter()
    note = ""
    try:
        res, note = fn()
        reason = ""
    except ValueError as err:            # a method that does not apply says why
        res, reason = None, str(err)
    except Exception as err:             # a method that broke: reported, never raised
        res, reason = None, f"failed ({type(err).__name__}: {err})"
    return MethodOutcome(name, res, reason, _time.perf_counter() - t0, note)


@functools.lru_cache(maxsize=32)
def _equilibria(eq, items, amplitude):
    from .equilibria import find_fixed_points
    values = dict(items)
    sys = eq.system(values)
    if sys.period is not None:                 # the unforced system's fixed points
        fp = eq.forcing_param
        x, v, a, t = eq.symbols
        g, forcing, Om, w_val = _split(eq, values)
        if forcing.has(t):
            from .systems import System
            f_g = sp.lambdify((t, (x, v), ()), (v, g + 0 * x), modules="numpy")
            sys = System(f_g, sys.states, {}, name="unforced")
    guesses = np.column_stack([np.linspace(-3 * amplitude, 3 * amplitude, 25), np.zeros(25)])
    pts = find_fixed_points(sys, guesses)
    return tuple(pts), ""


@functools.lru_cache(maxsize=32)
def _perturbation(eq, items, Omega_range, amplitude):
    from .perturbation import multiple_scales
    values = _with_forcing(eq, items, Omega_range)
    cl = eq.classify(values, amplitude)
    osc = eq.oscillator(values)                 # ValueError says why not
    note = ""
    if not cl.weakly_nonlinear:
        note = (f"strongly nonlinear at amplitude {amplitude:g} (nonlinear/linear force "
                f"{cl.nonlinearity:.2f}): first-order multiple scales is not to be trusted")
    if cl.forced:
        ms = multiple_scales(osc, resonance="primary")
        grid = np.linspace(*Omega_range, 161)
        return ms.slow_flow.steady_states(grid, eps=1.0), note
    return multiple_scales(osc), note


def _free_amplitude(ms, amplitude):
    """Limit-cycle amplitude of a first-order free modulation a' = f(a) (largest root), or
    None if a' does not depend on a (conservative)."""
    from .perturbation import a as sa, eps
    f = sp.expand(ms.a_dot.subs(eps, 1))
    if f == 0 or not f.has(sa):
        return None
    roots = [complex(r) for r in sp.Poly(sp.expand(f), sa).nroots()] if f.is_polynomial(sa) else []
    pos = [r.real for r in roots if abs(r.imag) < 1e-9 and r.real > 1e-9]
    return max(pos) if pos else None


def _curve_items(eq, items):
    """The parameter items without the swept forcing frequency (response curves do not
    depend on its current value, so a move of its slider reuses them)."""
    return tuple((k, v) for k, v in items if k != eq.forcing_param)


def _with_forcing(eq, items, Omega_range):
    values = dict(items)
    if Omega_range is not None and eq.forcing_param in eq.parameters:
        values.setdefault(eq.forcing_param, float(Omega_range[0]))
    return values


@functools.lru_cache(maxsize=32)
def _hb(eq, items, Omega_range, n_harmonics, start="low"):
    from .harmonic_balance import harmonic_balance_response
    values = _with_forcing(eq, items, Omega_range)
    sys = eq.system(values)
    if sys.period is None:
        raise ValueError("free oscillator: this harmonic balance needs a periodic forcing")
    if eq.acceleration.has(sp.sign, sp.Abs):
        raise ValueError("non-smooth term (sign or abs): the balance's Newton iterations and "
                         "their continuation are unreliable there; call "
                         "nv.harmonic_balance_response directly to try")
    lo, hi = Omega_range
    r = harmonic_balance_response(sys, Omega_range, n_harmonics=n_harmonics,
                                  param=eq.forcing_param, **HB_CONTINUATION,
                                  Omega0=lo if start == "low" else hi,
                                  direction=+1 if start == "low" else -1)
    return r, ""


def _hb_from_high(eq, items, Omega_range, n_harmonics):
    low, _ = _hb(eq, items, Omega_range, n_harmonics)
    hi = Omega_range[1]
    if low.success and len(low.values) and abs(low.values[-1] - hi) < 1e-6 * hi:
        raise ValueError("not needed: the branch from the low end reached the high end")
    return _hb(eq, items, Omega_range, n_harmonics, "high")


@functools.lru_cache(maxsize=32)
def _sweep(eq, items, Omega_range, direction, n_values, x0):
    from .sweeps import frequency_sweep
    values = _with_forcing(eq, items, Omega_range)
    sys = eq.system(values)
    if sys.period is None:
        raise ValueError("free oscillator: nothing to sweep")
    grid = np.linspace(*Omega_range, n_values)
    if direction == "down":
        grid = grid[::-1]
    # fixed-step RK4 (compiled once per equation, shared with the Poincaré section)
    r = frequency_sweep(sys, grid, param=eq.forcing_param, direction=direction, x0=list(x0),
                        n_transient=80, n_record=8, steps_per_period=64, method="rk4")
    return r, ""


def _at_frequency(eq, values, Omega):
    sys = eq.system(values)
    if sys.period is not None and Omega is not None:
        sys = sys.with_params(**{eq.forcing_param: Omega})
    return sys


@functools.lru_cache(maxsize=32)
def _poincare(eq, items, Omega, x0):
    from .maps import poincare_section
    sys = _at_frequency(eq, dict(items), Omega)
    if sys.period is not None:
        return poincare_section(sys, list(x0), 200, n_transient=100, steps_per_period=64), ""
    return poincare_section(sys, list(x0), 40, n_transient=10, normal=[0.0, 1.0],
                            offset=0.0), ""


#: The largest exponent's run, in forcing periods T: a transient from the end of the Poincaré
#: section (already on the attractor; the tangent vector aligns within a few periods), the
#: averaging time and the RK4 steps per period.  The finite-time scatter of a chaotic λ₁
#: falls as 1/sqrt(averaging): over 200 T about 0.01 (two-well Duffing), half that of 60 T.
LYAPUNOV_RUN = dict(transient=5, average=200, steps_per_period=64)


@functools.lru_cache(maxsize=32)
def _lyapunov(eq, items, Omega, x0):
    from .chaos import lyapunov_spectrum
    sys = _at_frequency(eq, dict(items), Omega)
    T = 2 * np.pi / Omega if sys.period is not None else 2 * np.pi
    start, t_transient = list(x0), 40 * T
    # the section's last point is on the attractor (at t = 0 mod T for a forced equation)
    try:
        sec = _poincare(eq, items, Omega, x0)[0]
        last = np.asarray(sec.x, dtype=float).reshape(2, -1)[:, -1]
        if np.all(np.isfinite(last)):
            start, t_transient = [float(c) for c in last], LYAPUNOV_RUN["transient"] * T
    except Exception:                     # noqa: BLE001 - no section: the long transient
        pass
    # the tangent kernel is compiled by numba once per equation and machine (the on-disk
    # kernel cache of nvlib._fast: ~1.5 s the first time, ~10 ms to load afterwards); a
    # redraw then costs a few ms
    spec = lyapunov_spectrum(sys, start, LYAPUNOV_RUN["average"] * T,
                             dt=T / LYAPUNOV_RUN["steps_per_period"],
                             t_transient=t_transient, n_exponents=1)
    return spec, ""


@functools.lru_cache(maxsize=32)
def _basins(eq, items, Omega, extent, n):
    from .attractors import basin_of_forced
    sys = _at_frequency(eq, dict(items), Omega)
    if sys.period is None:
        raise ValueError("free oscillator: basins of periodic attractors need a forcing "
                         "(use nv.basin_of_attraction for fixed points)")
    return basin_of_forced(sys, (-extent, extent), (-extent, extent), n=(n, n),
                           n_transient=60, n_record=16, steps_per_period=64,
                           max_amplitude=10 * extent), ""


@functools.lru_cache(maxsize=32)
def _simulation(eq, items, x0, t_end):
    from .simulate import simulate
    sys = eq.system(dict(items))
    tr = simulate(sys, list(x0), t_end, rtol=1e-9, atol=1e-11)
    return tr, ""


def analyze(equation, params=None, *, Omega_range=None, Omega=None, amplitude=None,
            x0=None, n_harmonics=5, n_values=30, basins=False, progress=False):
    r"""Run every method of the course that applies to a typed equation of motion.

    Parameters
    ----------
    equation : str or Equation
        Typed equation (parsed by :func:`parse_equation`) or a parsed one.
    params : dict
        A value for every parameter of the equation.
    Omega_range : (float, float), optional
        Forcing-frequency window of the response curves (forced equations); default
        (0.5, 1.6) times ω0 (or the typed frequency when there is no ω0).
    Omega : float, optional
        Forcing frequency of the Poincaré section and the Lyapunov exponent; default the
        typed (parameter) value.
    amplitude : float, optional
        Typical amplitude for the classification (weak or strong nonlinearity) and the
        equilibrium search; default 1.
    x0 : (float, float), optional
        Initial state of the simulations (default (0.1, 0)).
    n_harmonics : int
        Harmonics of the harmonic balance.
    n_values : int
        Frequencies of each simulated sweep.
    basins : bool or int
        Also compute the basins of the periodic attractors at ``Omega`` (forced equations;
        :func:`nvlib.basin_of_forced` on a grid of ``basins`` x ``basins`` initial states,
        40 for ``True``, over ±2 ``amplitude``).  Off by default (a few seconds).
    progress : bool
        Show a progress bar (tqdm) over the methods.

    Returns
    -------
    WorkbenchAnalysis
        Each method's result or the reason it does not apply; repeated calls reuse every
        part whose inputs did not change (``functools.lru_cache``).

    Examples
    --------
    >>> r = analyze("x'' + 0.2 x' + x + 0.3 x^3 = 0.2 cos(W t)", {"W": 1.2})
    >>> r["harmonic balance"].applies
    True
    """
    t_start = _time.perf_counter()
    eq = equation if isinstance(equation, Equation) else parse_equation(equation)
    values = eq.param_values(params)
    items = tuple(sorted(values.items()))
    amplitude = 1.0 if amplitude is None else float(amplitude)
    cl = eq.classify(values, amplitude)
    x0 = (0.1, 0.0) if x0 is None else tuple(float(c) for c in x0)
    if len(x0) != 2:
        raise ValueError(f"`x0` must be (x, x'), got {x0!r}.")
    if cl.forced:
        if Omega_range is None:
            w0 = cl.omega0 if np.isfinite(cl.omega0) else cl.forcing_frequency
            Omega_range = (0.5 * w0, 1.6 * w0)
        Omega_range = tuple(float(c) for c in Omega_range)
        if len(Omega_range) != 2 or not 0 < Omega_range[0] < Omega_range[1]:
            raise ValueError(f"`Omega_range` must be (low, high), 0 < low < high, got "
                             f"{Omega_range!r}.")
        Omega = cl.forcing_frequency if Omega is None else float(Omega)
        if not Omega > 0:
            raise ValueError(f"`Omega` must be > 0, got {Omega!r}.")
    else:
        Omega_range, Omega = None, None
    jobs = [("equilibria", lambda: _equilibria(eq, items, amplitude))]
    if cl.forced:
        ci = _curve_items(eq, items)
        # the unforced system's fixed points do not depend on the forcing frequency (kept
        # symbolic by numeric_acceleration): one key for every value, a slider move reuses it
        ei = tuple(sorted(_with_forcing(eq, ci, Omega_range).items()))
        jobs[0] = ("equilibria", lambda: _equilibria(eq, ei, amplitude))
        jobs += [("multiple scales", lambda: _perturbation(eq, ci, Omega_range, amplitude)),
                 ("harmonic balance", lambda: _hb(eq, ci, Omega_range, n_harmonics)),
                 # from the high end too: a softening oscillator's resonant branch is
                 # not connected to the low-frequency start
                 ("harmonic balance (from high)",
                  lambda: _hb_from_high(eq, ci, Omega_range, n_harmonics)),
                 ("sweep up", lambda: _sweep(eq, ci, Omega_range, "up", n_values, x0)),
                 ("sweep down", lambda: _sweep(eq, ci, Omega_range, "down", n_values, x0))]
    else:
        jobs += [("multiple scales", lambda: _perturbation(eq, items, None, amplitude)),
                 ("harmonic balance", lambda: (_ for _ in ()).throw(ValueError(
                     "free oscillator: this harmonic balance needs a periodic forcing "
                     "(the limit cycle comes from the simulation)"))),
                 ("simulation", lambda: _simulation(eq, items, x0, 200.0))]
    jobs += [("poincare", lambda: _poincare(eq, items, Omega, x0)),
             ("lyapunov", lambda: _lyapunov(eq, items, Omega, x0))]
    if basins:
        nb = 40 if basins is True else int(basins)
        if nb < 2:
            raise ValueError(f"`basins` must be True or a grid size >= 2, got {basins!r}.")
        jobs.append(("basins", lambda: _basins(eq, items, Omega, 2.0 * amplitude, nb)))
    else:
        jobs.append(("basins", lambda: (_ for _ in ()).throw(ValueError(
            "not requested: pass basins=True"))))
    methods = {}
    bar = progress_bar(jobs, progress, len(jobs), "workbench")
    for name, fn in bar:
        if progress:
            bar.set_postfix_str(name)
        methods[name] = _timed(name, fn)
    if cl.forced:
        # the curves' agreement depends only on the (cached) curves: a move of the forcing
        # frequency slider reuses it (about 15 ms of HB lookups)
        key = (eq, ci, Omega_range, n_harmonics, n_values, x0, amplitude)
        agreement = _FORCED_AGREEMENT.get(key)
        if agreement is None:
            agreement = _agreement(eq, values, cl, methods)
            if len(_FORCED_AGREEMENT) >= 32:
                _FORCED_AGREEMENT.pop(next(iter(_FORCED_AGREEMENT)))
            _FORCED_AGREEMENT[key] = agreement
        agreement = dict(agreement)
    else:
        agreement = _agreement(eq, values, cl, methods)
    return WorkbenchAnalysis(eq, values, cl, methods, Omega_range, Omega, agreement,
                             _time.perf_counter() - t_start)


#: _agreement of forced analyses by their curves' inputs (oldest dropped beyond 32).
_FORCED_AGREEMENT = {}


def _curve_gap(sweep, curves):
    """Largest relative distance of a simulated sweep's amplitudes from the nearest stable
    solution of the response ``curves`` at the same frequency (points where no curve has a
    stable solution are skipped)."""
    gaps = []
    for v, a in zip(sweep.values, sweep.amplitude):
        cand = []
        for c in curves:
            amps, st = np.asarray(c.amplitudes_at(v)), np.asarray(c.stable_at(v), dtype=bool)
            cand += list(amps[st])
        if cand and np.isfinite(a):
            gaps.append(min(abs(a - c) for c in cand) / max(abs(a), 1e-12))
    return float(max(gaps)) if gaps else float("nan")


def _agreement(eq, values, cl, methods):
    out = {}
    if cl.forced:
        for name in ("multiple scales", "harmonic balance", "sweep up", "sweep down"):
            runs = [methods.get(name)]
            if name == "harmonic balance":
                runs.append(methods.get("harmonic balance (from high)"))
            amps = [float(np.nanmax(m.result.amplitude)) for m in runs
                    if m is not None and m.applies and len(m.result.amplitude)]
            if amps:
                out[name] = max(amps)
        hbs = [methods.get(n) for n in ("harmonic balance", "harmonic balance (from high)")]
        hbs = [m.result for m in hbs if m is not None and m.applies and m.result.success]
        for name in ("sweep up", "sweep down"):
            m = methods.get(name)
            if hbs and m is not None and m.applies and len(m.result.values):
                out[f"{name} vs HB"] = _curve_gap(m.result, hbs)
    else:
        m = methods.get("multiple scales")
        if m is not None and m.applies:
            amp = _free_amplitude(m.result, cl.amplitude)
            if amp is not None:
                out["multiple scales"] = amp
        s = methods.get("simulation")
        if s is not None and s.applies:
            x = s.result.x[0]
            tail = x[len(x) // 2:]
            out["simulation"] = float(np.max(np.abs(tail)))
            # the backbone: frequency at the simulated amplitude, measured and by MS
            tt = s.result.t[len(x) // 2:]
            up = np.nonzero((tail[:-1] < 0) & (tail[1:] >= 0))[0]
            if len(up) >= 3:
                tc = tt[up] - tail[up] * (tt[up + 1] - tt[up]) / (tail[up + 1] - tail[up])
                out["frequency (simulation)"] = float(2 * np.pi / np.mean(np.diff(tc)))
                if m is not None and m.applies:
                    from .perturbation import a as sa, eps
                    w = m.result.frequency.subs(eps, 1).subs(sa, out["simulation"])
                    if w.is_number:
                        out["frequency (multiple scales)"] = float(w)
    return out
