"""Speed of harmonic balance with stability (issue 11), and the Python peers side by side.

Cases (after warm-up, median of 3, this machine):
  duffing   x'' + 0.1x' + x + 0.3x^3 = 0.2 cos(W t), W in [0.8, 2], 7 harmonics, Hill
            stability, about 200 points                                         budget 1 s
  chain     2-DOF chain, cubic spring to ground, both resonances (W in [0.3, 2.4]), 5
            harmonics, Hill stability, about 300 points                         budget 2 s
Peers: pyHarm (``pip install pyharm-os``), ``harmonicbalance`` and ``mousai`` run the same
Duffing response through an adapter each (``_pyharm``, ``_harmonicbalance``, ``_mousai``)
and are skipped, with the reason, when not installed or when their API fails (they are not
test dependencies; pyHarm pulls in jax, pandas and jupyterlab, so it was run from a venv of
its own).  None of them computes stability, so nvlib is also timed without it.  Peak and
folds of a traced branch are refined by a parabola through the three points around them;
the folds compared with are nvlib's (solved exactly).  Measured 2026-12-23 in one run on
the 2-core machine, loaded (load average 2.9, so the wall times are noisy: here nvlib
without stability came out slower than with it), median of 3 after warm-up:

  duffing, 7 harmonics   points  wall s  cpu s  peak (diff)         folds (diff)
  nvlib, Hill stability    215   0.599   0.436  1.615312 at 1.254104  1.168585, 1.257909
  nvlib, no stability      215   0.709   0.479
  pyHarm 1.2.2             198   0.875   0.639  1.3e-6 at 1.6e-6      1.4e-6, 2.3e-8
  harmonicbalance 0.2.0    198   1.527   1.032  1.3e-6 at 1.6e-6      1.4e-6, 2.3e-8
  mousai 0.3.1             200   7.964   5.438  4.4e-3 at 5.6e-3      1.1e-3, 3.4e-3

pyHarm and harmonicbalance land on the same points (presumably because both take the same
constant arclength step in the same coefficients from the same start); mousai has no
continuation (up and down sweeps on 100 frequencies each, folds from the jumps, good to
half a grid step, 0.006).  Peers run from their venv:
``PYTHONPATH=. /work/peers-venv/bin/python tests/benchmarks/bench_harmonic_balance.py``.
Run: ``make bench`` or ``.venv/bin/python tests/benchmarks/bench_harmonic_balance.py``.
Exit code 1 when a budget is exceeded: wall time, or the process CPU time when the load
average exceeds the number of cores (other jobs then decide the wall time).
"""
import os
import sys

import numpy as np

import nvlib as nv
from _timing import timed  # noqa: E402

DUFF = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=0.8)
CHAIN = nv.ForcedMDOF.chain([1, 1], [1, 1], [0.02, 0.02], cubic=[0.5, 0], forcing=[0.1, 0],
                            Omega=0.3)


def cases():
    yield ("duffing", 1.0, lambda: nv.harmonic_balance_response(DUFF, (0.8, 2.0), n_harmonics=7,
                                                                ds_max=0.025))
    yield ("chain", 2.0, lambda: nv.harmonic_balance_response(CHAIN, (0.3, 2.4), n_harmonics=5,
                                                              ds_max=0.065))


# --- peers: the same Duffing response (DUFF, W in [0.8, 2], 7 harmonics, ~200 points) ---
H, W_RANGE = 7, (0.8, 2.0)


def _x_max(c0, a, b, n=2048):
    """max_t |x(t)| of x = c0 + sum_k a_k cos(k w t) + b_k sin(k w t), on n samples."""
    spec = np.zeros(n // 2 + 1, complex)
    spec[0], spec[1:len(a) + 1] = c0 * n, 0.5 * n * (np.asarray(a) - 1j * np.asarray(b))
    return float(np.abs(np.fft.irfft(spec, n)).max())


def _parabola(y, i, d=None):
    """Parabola through y[i-1], y[i], y[i+1] (unit spacing): its value at offset d from i,
    or at its vertex when d is None; returns (offset, value)."""
    y0, y1, y2 = y[i - 1], y[i], y[i + 1]
    c = y0 - 2 * y1 + y2
    if d is None:
        d = 0.5 * (y0 - y2) / c if c else 0.0
    return d, y1 + 0.5 * d * (y2 - y0) + 0.5 * d * d * c


def _on_branch(W, A):
    """Peak (W, amplitude) and fold frequencies of a branch given as points in branch order:
    the largest amplitude and each turn of W, refined by a parabola through the three points
    around it (in the point index, about the arclength for a constant step)."""
    W, A = np.asarray(W, float), np.asarray(A, float)
    i = int(np.clip(np.argmax(A), 1, len(A) - 2))
    d, a = _parabola(A, i)
    peak = (_parabola(W, i, d)[1], a)
    dW = np.diff(W)
    turns = np.nonzero(dW[:-1] * dW[1:] < 0)[0] + 1
    return peak, sorted(_parabola(W, j)[1] for j in turns)


def _pyharm():
    """pyHarm (``pip install pyharm-os``): a ``Maestro`` built from an input dict: a 1-DOF
    ``substructure`` (M, C, K), a ``CubicSpring`` and a ``CosinusForcing`` to the ground;
    the ``frf`` study (tangent predictor, arclength corrector, scipy root) with a constant
    step.  Solution vectors are [c0, a1, b1, ..., aH, bH, W].  pyHarm has no stability."""
    import contextlib
    import logging
    import tempfile
    import warnings
    tmp = contextlib.chdir(tempfile.gettempdir())  # pyHarm writes .pyHarm/ in the cwd
    with tmp:
        import pyHarm
        from numba.core.errors import NumbaPerformanceWarning

    def run():
        one = lambda v: np.array([[v]])    # noqa: E731
        idata = {
            "system": {"type": "Base", "nh": H, "nti": 64},
            "substructures": {"m": {"type": "substructure", "ndofs": 1,
                                    "matrix": {"M": one(1.0), "C": one(0.1), "K": one(1.0)}}},
            "connectors": {
                "cubic": {"type": "CubicSpring", "connect": {"m": [0]}, "dirs": [0], "k": 0.3},
                "force": {"type": "CosinusForcing", "connect": {"m": [0]}, "dirs": [0],
                          "amp": 0.2}},
            "analysis": {"frf": {"study": "frf", "puls_inf": W_RANGE[0], "puls_sup": W_RANGE[1],
                                 "ds0": 0.027, "ds_max": 0.027, "stepsizer": "constant",
                                 "verbose": False}}}
        logging.disable(logging.CRITICAL)
        try:
            with tmp, warnings.catch_warnings():
                warnings.simplefilter("ignore", NumbaPerformanceWarning)
                m = pyHarm.Maestro(idata)
                m.operate()
        finally:
            logging.disable(logging.NOTSET)
        x = np.array([s.x for s in m.nls["frf"].SolList if s.flag_accepted])
        W = x[:, -1]
        A = [_x_max(r[0], r[1:-1:2], r[2:-1:2]) for r in x]
        return W, A
    return run, "no stability in pyHarm"


def _harmonicbalance():
    """``harmonicbalance``: the residual written with its ``Fourier`` objects (x.dt(), the
    cube through its time-domain nonlinearity) and traced by ``PredictorCorrectorSolver``
    (secant predictor, arclength corrector on scipy ``root``, its default finite-difference
    Jacobian) with a constant step.  Its solvers print a timing line per call (silenced).
    No stability."""
    import contextlib
    import io
    from harmonicbalance.fourier import Fourier
    from harmonicbalance.predictorcorrector import PredictorCorrectorSolver
    cos1 = np.r_[1.0, np.zeros(H - 1)]

    def residual(X):
        force = Fourier(0.0, 0.2 * cos1, np.zeros(H), X.omega, H)
        return X.dt().dt() + 0.1 * X.dt() + X + 0.3 * X**3 - force

    def run():
        X0 = Fourier(0.0, 0.3 * cos1, np.zeros(H), W_RANGE[0], H)
        with contextlib.redirect_stdout(io.StringIO()):
            sols = PredictorCorrectorSolver(residual, X0, *W_RANGE, 0.027).solve()
        W = [X.omega for X in sols]
        A = [_x_max(X.coeff_dc, X.coeffs_cos, X.coeffs_sin) for X in sols]
        return W, A
    return run, "no stability in harmonicbalance"


def _mousai():
    """``mousai``: ``hb_time`` (time-collocation harmonic balance on 2H + 1 samples,
    scipy ``newton_krylov``) at fixed frequencies; mousai has no continuation, so the
    response is a sweep up and a sweep down on 100 frequencies each, every solve started
    from the previous one (after a jump: from the other sweep at that frequency, then from
    the linear response).  The folds are where a sweep jumps, reported as the middle of the
    jump's grid interval (+-0.006); the unstable branch is not reached.  No stability."""
    import warnings
    import mousai as ms

    def acc(x, v, p):
        return np.array([[0.2 * np.cos(p["omega"] * p["cur_time"]) - 0.1 * v[0] - x[0]
                          - 0.3 * x[0]**3]])

    def amp(x):                            # samples -> max |x(t)| (Fourier interpolated)
        c = np.fft.rfft(x[0]) / x.shape[1]
        return _x_max(c[0].real, 2 * c[1:].real, -2 * c[1:].imag)

    def sweep(Ws, x, other=None):
        out = []
        for k, W in enumerate(Ws):
            t = np.linspace(0, 2 * np.pi / W, 2 * H + 1, endpoint=False)
            linear = 0.2 / (1 - W * W) * np.cos(W * t)[None]
            for guess in [x] + ([other[k]] if other else []) + [linear]:
                try:
                    x = ms.hb_time(acc, guess, omega=W, num_harmonics=H, params={})[1]
                    break
                except Exception:          # scipy NoConvergence: next starting guess
                    continue
            else:
                raise RuntimeError(f"hb_time did not converge at W = {W:.4f}")
            out.append(x)
        return out

    def run():
        Ws = np.linspace(*W_RANGE, 100)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            up = sweep(Ws, np.zeros((1, 2 * H + 1)))
            down = sweep(Ws[::-1], up[-1], up[::-1])[::-1]
        Au, Ad = np.array([amp(x) for x in up]), np.array([amp(x) for x in down])
        folds = []
        for A in (Ad, Au):                 # the largest jump of each sweep
            j = int(np.argmax(np.abs(np.diff(A))))
            folds.append(0.5 * (Ws[j] + Ws[j + 1]))
        i = int(np.argmax(Au))
        return Ws[i], Au[i], folds, 2 * len(Ws)
    return run, "no continuation, no stability in mousai"


def peers(ref):
    """Each peer on the same Duffing response as nvlib's ``duffing`` case, against ``ref``
    (nvlib's result): rows (label, text).  A peer that is not installed or fails is skipped
    with the reason; the bench never stops on a peer."""
    (W0, A0), _ = _on_branch(ref.Omega, ref.amplitude)
    F0 = sorted(sp.value for sp in ref.special("fold"))
    rows = []
    for label, adapter in (("pyHarm", _pyharm), ("harmonicbalance", _harmonicbalance),
                           ("mousai", _mousai)):
        try:
            run, note = adapter()
        except ImportError as e:
            rows.append((label, f"skipped: not installed ({e})"))
            continue
        try:
            out, wall, cpu = timed(run)
            if len(out) == 2:              # points of a traced branch
                (Wp, Ap), folds = _on_branch(*out)
                n = len(out[0])
            else:
                Wp, Ap, folds, n = out
            if len(folds) != 2:
                raise RuntimeError(f"{len(folds)} folds found, not 2")
            dF = "  ".join(f"{f:.6f} ({abs(f - g):.1e})" for f, g in zip(folds, F0))
            rows.append((label, f"{n:4d} points  wall {wall:6.3f} s  cpu {cpu:6.3f} s  "
                                f"peak {Ap:.6f} ({abs(Ap - A0):.1e}) at W {Wp:.6f} "
                                f"({abs(Wp - W0):.1e})  folds {dF}  [{note}]"))
        except Exception as e:             # the peer's API failed: report, go on
            rows.append((label, f"skipped: {type(e).__name__}: {e}"))
    return rows


def main():
    ok, results = True, {}
    load = os.getloadavg()[0]
    busy = load > (os.cpu_count() or 1)
    print(f"load average {load:.2f} on {os.cpu_count()} cores"
          + (": machine busy, budgets checked on the process CPU time" if busy else ""))
    for name, budget, f in cases():
        fr, wall, cpu = timed(f)
        results[name] = fr
        t = cpu if busy else wall
        folds = ", ".join(f"{sp.value:.6f}" for sp in sorted(fr.special("fold"),
                                                             key=lambda sp: sp.value))
        flag = "ok" if t < budget else "OVER BUDGET"
        print(f"{name:8s} {fr.n_points:4d} points  wall {wall:6.3f} s  cpu {cpu:6.3f} s  "
              f"(budget {budget:.1f} s, {flag})  folds [{folds}]")
        ok &= t < budget
    ref, wall, cpu = timed(lambda: nv.harmonic_balance_response(DUFF, (0.8, 2.0),
                                                               n_harmonics=5, ds_max=0.03))
    print(f"nvlib    5 harmonics, {ref.n_points} points, wall {wall:.3f} s, cpu {cpu:.3f} s "
          "with Hill stability")
    ref = results["duffing"]
    _, wall, cpu = timed(lambda: nv.harmonic_balance_response(DUFF, W_RANGE, n_harmonics=H,
                                                             ds_max=0.025, stability=None))
    (Wp, Ap), _ = _on_branch(ref.Omega, ref.amplitude)
    print(f"peers on the duffing case (nvlib: {ref.n_points} points, without stability wall "
          f"{wall:.3f} s, cpu {cpu:.3f} s; peak {Ap:.6f} at W {Wp:.6f}); in brackets the "
          "absolute difference from nvlib")
    for label, text in peers(ref):
        print(f"  {label:16s} {text}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
