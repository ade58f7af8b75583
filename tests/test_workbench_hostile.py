"""Hostile and malformed equations for the workbench parser: each one a ValueError that
says what was not understood (and where), with nothing evaluated on the way."""
import builtins

import pytest
import sympy

import nvlib as nv

wb = nv.workbench
GOOD = "x'' + 0.1 x' + x + 0.5 x^3 = 0.3 cos(W t)"

HOSTILE = [
    ("__import__('os').system('ls')", "'_'"),
    ("x'' + __import__('os').system('ls') = 0", "'_'"),
    ("x.__class__ = 0", "attribute access"),
    ("x'' + x.real = 0", "attribute access"),
    ("lambda: 0", "keyword 'lambda'"),
    ("x'' + (lambda: 0)() = 0", "keyword 'lambda'"),
    ("().__class__.__bases__", "attribute access"),
    ("x'' + ().__class__.__bases__[0] = 0", "attribute access"),
    ("x'' + eval(x) = 0", "keyword 'eval'"),
    ("x'' + exec(x) = 0", "keyword 'exec'"),
    ("x'' + open(x) = 0", "unknown function 'open'"),
    ("x'' + os = system", "parameter"),            # names are harmless symbols: see below
    ("x'' + 'ls' = 0", "prime"),
    ('x\'\' + "ls" = 0', "string quote"),
    ("x'' + x[0] = 0", "bracket '['"),
    ("x'' + {x} = 0", "bracket '{'"),
    ("x'' + f(x, 1) = 0", "','"),
    ("x'' + f(x) = 0", "unknown function 'f'"),
    ("x'' + sin(x, 1) = 0", "','"),
    ("x'' + x; import os = 0", "';'"),
    ("x'' + x @ x = 0", "'@'"),
    ("x'' + 1.0.real = 0", "after a number"),
    ("x'' + 1_000 x = 0", "'_'"),
]


@pytest.fixture
def nothing_evaluated(monkeypatch):
    """Fail the test if the parser imports anything, calls eval/exec or hands a string to
    sympy's sympify/parse_expr."""
    calls = []
    real_import = builtins.__import__
    for warm in (GOOD, "x'' + sin(x) + exp(x) + tanh(x) + sign(x) + abs(x) + sqrt(x) = 0"):
        wb.parse_equation(warm)          # sympy's own lazy imports happen here, not below

    def guard_import(name, *args, **kwargs):
        calls.append(("import", name))
        return real_import(name, *args, **kwargs)

    def forbidden(what):
        def f(*args, **kwargs):
            calls.append((what, args[:1]))
            raise AssertionError(f"{what} called during parsing")
        return f

    import sympy.parsing.sympy_parser as spp
    monkeypatch.setattr(builtins, "eval", forbidden("eval"))
    monkeypatch.setattr(builtins, "exec", forbidden("exec"))
    monkeypatch.setattr(spp, "parse_expr", forbidden("parse_expr"))
    import importlib
    sympify_module = importlib.import_module("sympy.core.sympify")
    real_sympify = sympify_module.sympify

    def guarded_sympify(a, *args, **kwargs):
        if isinstance(a, str):
            calls.append(("sympify", a))
            raise AssertionError("sympify of a string during parsing")
        return real_sympify(a, *args, **kwargs)
    monkeypatch.setattr(sympify_module, "sympify", guarded_sympify)
    monkeypatch.setattr(sympy, "sympify", guarded_sympify)
    monkeypatch.setattr(builtins, "__import__", guard_import)
    yield calls
    monkeypatch.setattr(builtins, "__import__", real_import)


@pytest.mark.parametrize("text, fragment", [h for h in HOSTILE if h[1] != "parameter"])
def test_hostile_input_rejected(text, fragment, nothing_evaluated):
    with pytest.raises(ValueError) as info:
        wb.parse_equation(text)
    msg = str(info.value)
    assert fragment in msg, msg
    assert "column" in msg
    bad = [c for c in nothing_evaluated if c[0] != "import" or c[1] in ("os", "subprocess")]
    assert not bad, bad


def test_good_equation_evaluates_nothing(nothing_evaluated):
    eq = wb.parse_equation(GOOD)
    assert eq.parameters == ("W",)
    assert not [c for c in nothing_evaluated if c[0] != "import"]
    assert not [c for c in nothing_evaluated if c[1] in ("os", "subprocess", "shutil")]


def test_names_are_only_symbols():
    # 'os' and 'system' are not looked up anywhere: they become parameters
    eq = wb.parse_equation("x'' + os x = system")
    assert eq.parameters == ("os", "system")
    assert all(isinstance(s, sympy.Symbol) for s in eq.acceleration.free_symbols)


@pytest.mark.parametrize("text, fragment", [
    ("x'' + (x + 1 = 0", "unbalanced bracket"),
    ("x'' + x) = 0", "not understood here"),
    ("x'' + sin(x = 0", "')' closing sin"),
    (")x'' = 0", "without '('"),
    ("x'' + foo(x) = 0", "unknown function 'foo'"),
    ("x'' + log(x) = 0", "unknown function 'log'"),
    ("x''' + x = 0", "order 3"),
    ("x'''' + x = 0", "order 4"),
    ("t'' + x = 0", "not the state"),
    ("W'' = 0", "not the state"),
    ("0.1 + W = cos(t)", "no state"),
    ("y'' + y = 0", "not the state 'x'"),
    ("y + 1 = 0", "no state 'x'"),
    ("x'' + x", "no '='"),
    ("x'' = x = 0", "second '='"),
    ("x + x' = 0", "no second derivative"),
    ("x''^2 + x = 0", "linearly"),
    ("x x'' + x = 0", "linearly"),
    ("x'' + x = cos(x t)", "cos(w t)"),
    ("x'' + x = t", "cos(w t)"),
    ("x'' + x = cos(t) + cos(2 t)", "one frequency"),
    ("x'' + 1e1000000 x = 0", "exponent"),
    ("x'' + 1e400 x = 0", "exponent"),
    ("x'' + 9**9**9 x = 0", "beyond"),
    ("x'' + 10^400 x = 0", "beyond"),
    ("x'' + 1e200^2 x = 0", "beyond 1e300"),
    ("x'' + x^1000 = 0", "beyond"),
    ("x'' + " + "9" * 30 + " x = 0", "digits"),
    ("x'' + x/0 = 0", "division by zero"),
    ("x'' + ((x + 1)^64)^64 = 0", "degree up to 4096"),
    ("x'' + (x + 1)^30 (x + 2)^30 (x + 3)^30 = 0", "degree up to 90"),
    ("x'' + x = 0 # comment", "'#'"),
    ("x'' + x = 0\x00", "'\\x00'"),
    ("x'' + ｘ = 0", "not understood"),
    ("x'' + " + "(" * 60 + "x" + ")" * 60 + " = 0", "nesting"),
    ("x'' + " + "-" * 60 + "x = 0", "nesting"),
    ("x'' + x = 0" + " + x" * 200, "longer than"),
    ("x'' + x^ = 0", "not understood"),
    ("x'' + * x = 0", "not understood"),
    ("x'' + = 0", "not understood"),
    ("", "empty"),
    ("   ", "empty"),
    ("x'' + ' x = 0", "prime"),
    ("x'' + abcdefghijklmnopqrstuvwxyz x = 0", "longer than"),
    ("x'' + sin x = 0", "in brackets"),
])
def test_malformed_input(text, fragment):
    with pytest.raises(ValueError) as info:
        wb.parse_equation(text)
    assert fragment in str(info.value), str(info.value)
    assert str(info.value).startswith("`text`")


def test_column_is_reported():
    with pytest.raises(ValueError, match="column 8"):
        wb.parse_equation("x'' + x.real = 0")
    with pytest.raises(ValueError, match="column 9") as info:
        wb.parse_equation("x'' + 2 foo(x) = 0")
    assert "^" in str(info.value)


def test_not_a_string_and_bad_names():
    with pytest.raises(ValueError, match="`text` must be a string"):
        wb.parse_equation(b"x'' + x = 0")
    with pytest.raises(ValueError, match="`state`"):
        wb.parse_equation("x'' + x = 0", state="__class__")
    with pytest.raises(ValueError, match="`time`"):
        wb.parse_equation("x'' + x = 0", time="sin")
    eq = wb.parse_equation("q'' + q = cos(s)", state="q", time="s")
    assert eq.forcing_frequency == 1


def test_bad_params():
    eq = wb.parse_equation(GOOD)
    with pytest.raises(ValueError, match="W must be a real number"):
        eq.system({"W": "1.2; import os"})
    with pytest.raises(ValueError, match="finite"):
        eq.system({"W": float("inf")})
    with pytest.raises(ValueError, match="forcing frequency W must be > 0"):
        eq.system({"W": -1.0})
    with pytest.raises(ValueError, match="Omega_range"):
        wb.analyze(eq, {"W": 1.0}, Omega_range=(2.0, 1.0))
