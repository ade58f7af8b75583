r"""The multiple-scales engine for N coupled modes (used with N = 1 by :func:`multiple_scales`).

Equations :math:`D_t^2 u_i + \omega_i^2 u_i = F_i(u_1, \dots, u_N, v_1, \dots, v_N, t;
\varepsilon)`, :math:`i = 1..N`, with :math:`d/dt = D_0 + \varepsilon D_1 + \varepsilon^2 D_2`.
The fast time is carried by generator symbols (``gens``, each :math:`e^{i f T_0}` with
frequency f); mode i oscillates as :math:`A_i g^{k_i} + \bar A_i g^{-k_i}` (a monomial of the
generators whose frequency is :math:`\omega_i`).  Slow generators (the phase of a detuned
forcing, :math:`e^{i\sigma T_1}`) have given slow derivatives.  An internal resonance
:math:`\omega_2 = 3\omega_1 + \varepsilon\sigma` is written with mode 2 on the monomial
:math:`B^3` of the base :math:`B = e^{i\omega_1T_0}` and the detuning moved into
:math:`F_2` as :math:`-(6\varepsilon\omega_1\sigma + \varepsilon^2\sigma^2)u_2`; then the
secular terms of every equation are coefficients of one monomial, and the same code
derives :math:`D_kA_i = G_{i,k}(A, \bar A)` for every mode.
"""
from __future__ import annotations

import sympy as sp

from ._algebra import conjugate, harmonics, is_zero, substitute_series_multi

I = sp.I


class ModalScales:
    """One derivation (internal).

    Parameters
    ----------
    pterms : list of dict
        For each equation, ``{exponents: coefficient}`` of F_i as a polynomial in
        ``(u_1..u_N, v_1..v_N)`` (exponent tuples of length 2N); coefficients may contain
        eps, fast and slow generators.
    gens, freqs : tuple
        Fast generators and their frequencies.
    modes : list of (A, Abar, key, omega)
        Amplitude symbols, exponent tuple of the mode's monomial over ``gens`` and the
        linear frequency of its equation.
    slow : dict
        ``{generator: {n: rate}}``: D_n g = rate (omitted orders: 0).
    order : int
    particular0 : list of sympy.Expr, optional
        Response of each equation to its hard forcing (added to u_0).
    """

    def __init__(self, pterms, gens, freqs, modes, slow, order, particular0=None):
        self.pterms, self.gens, self.freqs = pterms, tuple(gens), tuple(freqs)
        self.modes, self.slow, self.order = modes, slow, order
        self.n = len(modes)
        self.particular0 = particular0 or [sp.S.Zero] * self.n
        self.rate_syms = {k: [(sp.Symbol(f"{A.name}_{k}"), sp.Symbol(f"{Ab.name}_{k}"))
                              for A, Ab, _, _ in modes] for k in range(1, order + 1)}
        swaps = [(A, Ab) for A, Ab, _, _ in modes]
        for k in self.rate_syms:
            swaps += self.rate_syms[k]
        self._swaps = tuple(swaps)
        self._inverse = self.gens + tuple(slow)

    # -- operators -----------------------------------------------------------------------
    def monomial(self, key):
        return sp.Mul(*[g**e for g, e in zip(self.gens, key)])

    def frequency(self, key):
        return sum((e * f for e, f in zip(key, self.freqs)), sp.S.Zero)

    def conj(self, e):
        return conjugate(e, swaps=self._swaps, inverse=self._inverse)

    def D0(self, e):
        return sp.expand(sum((I * f * g * sp.diff(e, g) for g, f in zip(self.gens, self.freqs)),
                             sp.S.Zero))

    def rates(self, G):
        """{n: {symbol: D_n symbol}} with the solved G where known, placeholders otherwise."""
        out = {}
        for n in range(1, self.order + 1):
            r = {}
            for i, (A, Ab, _, _) in enumerate(self.modes):
                if (i, n) in G:
                    r[A], r[Ab] = G[(i, n)], self.conj(G[(i, n)])
                else:
                    r[A], r[Ab] = self.rate_syms[n][i]
            for g, rr in self.slow.items():
                r[g] = rr.get(n, sp.S.Zero)
            out[n] = r
        return out

    @staticmethod
    def Dn(e, rates):
        return sp.expand(sum((r * sp.diff(e, s) for s, r in rates.items() if r != 0), sp.S.Zero))

    # -- derivation ------------------------------------------------------------------------
    def zeroth(self):
        return [sp.expand(A * self.monomial(key) + Ab / self.monomial(key) + p)
                for (A, Ab, key, _), p in zip(self.modes, self.particular0)]

    def residuals(self, k, us, G):
        """R_{i,k} of every equation, with u_{i,k} = 0."""
        rates = self.rates(G)
        Dops = [self.D0] + [lambda e, r=rates[n]: self.Dn(e, r) for n in range(1, k + 1)]
        Us, Vs = [], []
        for i in range(self.n):
            U = list(us[i]) + [sp.S.Zero] * (k + 1 - len(us[i]))
            Us.append(U)
            Vs.append([sp.expand(sum(Dops[j](U[m - j]) for j in range(m + 1)))
                       for m in range(k + 1)])
        out = []
        for i in range(self.n):
            F = substitute_series_multi(self.pterms[i], Us + Vs, k)[k]
            lhs = sp.S.Zero
            for a_ in range(k + 1):
                for b_ in range(k + 1 - a_):
                    l = k - a_ - b_
                    if l != k:
                        lhs += Dops[a_](Dops[b_](Us[i][l]))
            out.append(sp.expand(F - lhs))
        return out

    def particular(self, i, R):
        _, _, key, w = self.modes[i]
        neg = tuple(-x for x in key)
        out = sp.S.Zero
        for hk, c in harmonics(R, self.gens).items():
            if hk in (key, neg):
                if not is_zero(c):
                    raise RuntimeError("internal: secular terms left in the particular solution")
                continue
            den = sp.simplify(w**2 - self.frequency(hk)**2)
            if den == 0:
                raise ValueError(
                    "`resonance`: a small divisor (a resonant harmonic) appears at "
                    f"frequency {self.frequency(hk)}; declare the resonance ('primary', "
                    "'superharmonic', 'subharmonic' or 'parametric').")
            out += sp.expand(c / den) * self.monomial(hk)
        return sp.expand(out)

    def run(self, last_particular=True):
        """Solve order by order; sets ``us[i][k]`` and ``G[(i, k)]``.

        ``last_particular=False`` skips the particular solutions of the last order, which
        no secular condition needs (``us[i]`` then stops at order ``order - 1``).
        """
        us = [[u0] for u0 in self.zeroth()]
        G = {}
        for k in range(1, self.order + 1):
            Rs = self.residuals(k, us, G)
            for i, R in enumerate(Rs):
                _, _, key, w = self.modes[i]
                sec = sp.expand(harmonics(R, self.gens).get(key, sp.S.Zero))
                Ak = self.rate_syms[k][i][0]
                coef = sec.coeff(Ak)
                if sp.simplify(coef + 2 * I * w) != 0:
                    raise RuntimeError(f"internal: unexpected coefficient {coef} of D_{k}A")
                G[(i, k)] = sp.expand(-(sec - coef * Ak) / coef)
            if k == self.order and not last_particular:
                break
            for i, R in enumerate(Rs):
                repl = {}
                for j in range(self.n):
                    Ak, Abk = self.rate_syms[k][j]
                    repl[Ak] = G[(j, k)]
                    repl[Abk] = self.conj(G[(j, k)])
                us[i].append(self.particular(i, sp.expand(R.xreplace(repl))))
        self.us, self.G = us, G
        return self
