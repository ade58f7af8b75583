"""Build lectures/m3-perturbation-methods/l20-incremental-harmonic-balance.ipynb (nbformat,
no outputs).  Run: python tools/make_l20.py"""
import pathlib

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "lectures" / "m3-perturbation-methods" / "l20-incremental-harmonic-balance.ipynb"
cells = []


def md(s):
    cells.append(new_markdown_cell(s.strip("\n")))


def code(s, solution=False):
    c = new_code_cell(s.strip("\n"))
    if solution:
        c.metadata = {"jupyter": {"source_hidden": True}, "tags": ["hide-input", "solution"]}
    cells.append(c)


md(r"""
# Lecture 20 · Incremental harmonic balance

*Module 3 — Approximate (perturbation) methods · course lecture 3.10*
""")
md(r"""
## What you will learn

- The incremental harmonic balance (IHB) method of Lau and Cheung: linearise the equations of motion about the current Fourier coefficients, average the increment equation over the harmonics, and iterate.
- Why an IHB iteration *is* a Newton step on the harmonic-balance residual, checked number by number.
- Arclength control, which takes the iteration round a fold and onto the unstable branch of the Duffing response.
- Stability from the same matrices by Hill's method, and how to pick the physical Floquet exponents among the spurious ones.
- A two-degree-of-freedom chain with a cubic spring: both resonances, their folds, and agreement with shooting.

Prerequisites: harmonic balance and AFT ([Lecture 16](l16-harmonic-balance.ipynb)); Floquet multipliers ([Lecture 25](../m4-stability-bifurcation/l25-stability-of-periodic-response.ipynb)); continuation ([Lecture 29](../m5-numerical-techniques/l29-model-reduction-continuation.ipynb)).
""")
code(r"""
import numpy as np
import matplotlib.pyplot as plt
import nvlib as nv
""")
md(r"""
## Recap

The seed lists this lecture only by its title in the course plan (Module 3, lecture 10: *Incremental Harmonic Balance method*) and cites Lau, Cheung and Wu (1983) among its references. It has no equations or figures of its own. We use the forced Duffing oscillator of the seed's Eq. 1.3.9 and, for two degrees of freedom, a chain of masses like those of Module 2. Equation numbers (20.x) are this lecture's.

A structure with $n$ degrees of freedom, forced at frequency $\Omega$,

$$\mathbf M\ddot{\mathbf x} + \mathbf C\dot{\mathbf x} + \mathbf K\mathbf x + \mathbf f(\mathbf x, \dot{\mathbf x}) = \mathbf F\cos\Omega t, \tag{20.1}$$

is written in the time $\tau = \Omega t$, so that a period is always $2\pi$ and $\Omega$ shows up as a coefficient: $\Omega^2\mathbf M\mathbf x'' + \Omega\mathbf C\mathbf x' + \dots$ (primes are $d/d\tau$). Each coordinate is a truncated Fourier series $x_i = \sum_{k=0}^{H}(a_{ik}\cos k\tau + b_{ik}\sin k\tau)$, i.e. $\mathbf x = \boldsymbol\Phi\mathbf a$.

**The incremental step.** Lau and Cheung set $\mathbf a = \mathbf a_0 + \Delta\mathbf a$, $\Omega = \Omega_0 + \Delta\Omega$, keep the terms linear in the increments,

$$\Omega_0^2\mathbf M\Delta\mathbf x'' + \Omega_0(\mathbf C + \mathbf f_{\dot x})\Delta\mathbf x' + (\mathbf K + \mathbf f_x)\Delta\mathbf x = -\mathbf r_0 - \frac{\partial\mathbf r}{\partial\Omega}\Delta\Omega, \tag{20.2}$$

($\mathbf r_0$ is the residual of the current iterate), and apply the Galerkin average over each harmonic (their "Ritz procedure"). The result is a linear system for the increments of the coefficients,

$$\mathbf K_{mc}\,\Delta\mathbf a = -\mathbf R - \mathbf R_{mc}\,\Delta\Omega. \tag{20.3}$$

$\mathbf R$ is the harmonic-balance residual of Lecture 16 (Eq. 16.2): the "corrective vector", which vanishes at a solution. $\mathbf K_{mc} = \partial\mathbf R/\partial\mathbf a$ is its Jacobian, and $\mathbf R_{mc} = \partial\mathbf R/\partial\Omega$. So at fixed $\Omega$ ($\Delta\Omega = 0$) the IHB iteration is exactly Newton's method on $\mathbf R(\mathbf a) = \mathbf 0$. The method was derived from the equations of motion rather than from the residual, which is why it looks different in the literature.

**Arclength control.** At a fold $\mathbf K_{mc}$ is singular and a step at fixed $\Omega$ fails. Making $\Omega$ an unknown too and adding the constraint

$$\lVert\mathbf a - \mathbf a_p\rVert^2 + (\Omega - \Omega_p)^2 = \Delta s^2 \tag{20.4}$$

(a distance $\Delta s$ from the previous point $p$ on the curve) gives a bordered system that stays regular at the fold. This is the arclength IHB. `nv.harmonic_balance_response` uses the same bordered Newton step, with Keller's linearised form of (20.4), inside nvlib's continuation.

**Hill's method.** The variational equation of (20.1) about a periodic solution has periodic coefficients. Put $\mathbf y = e^{\lambda t}\mathbf p(t)$ with $\mathbf p$ expanded in the same harmonics. The Galerkin average gives the quadratic eigenvalue problem

$$\bigl[\mathbf K_{mc} + \lambda\boldsymbol\Delta_1 + \lambda^2\mathbf M\otimes\mathbf I\bigr]\mathbf p = \mathbf 0. \tag{20.5}$$

$\mathbf K_{mc}$ is again the Jacobian, and $\boldsymbol\Delta_1$ is assembled from the same pieces. The solution is stable when the Floquet exponents $\lambda$ have negative real parts; the multipliers of Lecture 25 are $e^{\lambda T}$. At a fold $\det\mathbf K_{mc} = 0$, so $\lambda = 0$ is an exponent: the stability changes exactly at the folds of the balance.
""")
md(r"""
## 1. One incremental step is one Newton step

Take $\ddot x + 0.1\dot x + x + 0.3x^3 = 0.2\cos\Omega t$ at $\Omega = 1.2$, with $H = 5$, starting from zero coefficients. `nv.incremental_harmonic_balance` builds $\mathbf K_{mc}$, $\mathbf R$ and $\mathbf R_{mc}$ by summing (20.2) over the time samples of one period. This is an assembly independent of the one used by the library's solver. We check:

- $\mathbf K_{mc}$ and $\mathbf R_{mc}$ against central differences of the residual `nv.harmonic_balance_residual`;
- the iterates against Newton's method written out with that difference Jacobian;
- the end point against `nv.solve_harmonic_balance` (a different root finder).
""")
code(r"""
duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.2)
H1, W1 = 5, 1.2
ihb = nv.incremental_harmonic_balance(duff, W1, n_harmonics=H1)
assert ihb.success

def residual(z, W=W1):
    return nv.harmonic_balance_residual(duff, W, z, n_harmonics=H1)

def fd_jacobian(z, h=1e-6):
    return np.column_stack([(residual(z + h * e) - residual(z - h * e)) / (2 * h)
                            for e in np.eye(z.size)])

z_end = ihb.solution.coefficients
dR_dW = (residual(z_end, W1 + 1e-6) - residual(z_end, W1 - 1e-6)) / 2e-6
jac_gap = np.max(np.abs(ihb.jacobian - fd_jacobian(z_end)))
dW_gap = np.max(np.abs(ihb.dR_dOmega - dR_dW))
assert jac_gap < 1e-8 and dW_gap < 1e-8

# Newton's method written out, from the same start
z = np.zeros(2 * H1 + 1)
newton = [z]
for _ in range(ihb.n_iterations):
    z = z - np.linalg.solve(fd_jacobian(z), residual(z))
    newton.append(z)
iter_gap = np.max(np.abs(np.array(newton).T - ihb.iterates[:-1]))
assert iter_gap < 1e-7
ref = nv.solve_harmonic_balance(duff, W1, n_harmonics=H1)
assert np.max(np.abs(ref.coefficients - z_end)) < 1e-10
""")
code(r"""
# NBVAL_CHECK_OUTPUT
print(f"IHB at Omega = {W1}: {ihb.n_iterations} iterations, a1 = {ihb.solution.amplitude(1):.6f}, "
      f"a3 = {ihb.solution.amplitude(3):.6f}")
print("max |R| per iteration:", " ".join(f"{r:.1e}" for r in ihb.history[0]))
print(f"K_mc vs differences of R: {'< 1e-8' if jac_gap < 1e-8 else jac_gap}; "
      f"R_mc: {'< 1e-8' if dW_gap < 1e-8 else dW_gap}")
print(f"IHB iterates vs Newton on R: {'< 1e-7' if iter_gap < 1e-7 else iter_gap}")
""")
md(r"""
The residual falls as $2\times10^{-1}, 2\times10^{-2}, 9\times10^{-4}, 3\times10^{-6}, 3\times10^{-11}$: from the third step on the number of correct digits doubles, the signature of Newton's method. Every IHB iterate coincides with the Newton iterate to the accuracy of the difference Jacobian.

## 2. Arclength control: round the fold and onto the unstable branch

We start on the upper branch at $\Omega = 1.2$ and take arclength IHB steps (20.4) of $\Delta s = 0.1$. The first predictor is the tangent; after that it is the secant through the last two points. Each step converges in about three iterations, even at the fold where $\mathbf K_{mc}$ is singular. The reference curve is nvlib's continuation with the same $H$; we ask it for the amplitudes at each IHB frequency.
""")
code(r"""
curve = nv.harmonic_balance_response(duff.with_params(omega=0.8), (0.8, 2.0), n_harmonics=H1)
assert curve.success and len(curve.special("fold")) == 2
prev = nv.solve_harmonic_balance(duff, W1, n_harmonics=H1, x0=curve.state_at(W1)[-1])
steps, before = [prev], None
for k in range(20):
    if before is None:
        st = nv.incremental_harmonic_balance(duff, n_harmonics=H1, previous=prev, ds=0.1)
    else:
        st = nv.incremental_harmonic_balance(duff, 2 * prev.Omega - before.Omega, H1,
                                             x0=2 * prev.coefficients - before.coefficients,
                                             previous=prev, ds=0.1)
    assert st.success and st.n_iterations <= 5
    before, prev = prev, st.solution
    steps.append(prev)
W_ihb = np.array([s.Omega for s in steps])
A_ihb = np.array([s.max_amplitude for s in steps])
stable_ihb = np.array([np.all(s.hill().real < 0) for s in steps])
# every IHB point lies on the continued curve
off = max(np.min(np.abs(curve.amplitudes_at(w) - a)) for w, a in zip(W_ihb, A_ihb))
assert off < 1e-3
fold_up = max(sp.value for sp in curve.special("fold"))
assert W_ihb.max() < fold_up + 1e-12 and W_ihb.max() > fold_up - 1e-3
assert stable_ihb[0] and not stable_ihb[-1]          # past the fold: the middle branch
""")
code(r"""
# NBVAL_CHECK_OUTPUT
print(f"{len(steps) - 1} arclength steps from Omega = {W1} to {W_ihb[-1]:.5f}, turning at "
      f"Omega = {W_ihb.max():.5f} (fold of the curve: {fold_up:.6f})")
print(f"largest distance of an IHB point from the curve (max |x|): {off:.1e}")
print("Hill stability along the steps:", "".join("s" if s else "u" for s in stable_ihb))
""")
code(r"""
fig, ax = plt.subplots(figsize=(7.2, 4.0))
curve.plot(ax=ax, color="0.5", label=f"continuation, H = {H1}")
ax.plot(W_ihb[stable_ihb], A_ihb[stable_ihb], "o", color="tab:blue", ms=5, label="IHB steps, stable")
ax.plot(W_ihb[~stable_ihb], A_ihb[~stable_ihb], "o", color="tab:red", mfc="white", ms=5,
        label="IHB steps, unstable (Hill)")
ax.set_xlim(0.9, 1.6)
ax.legend(fontsize="small")
ax.set_title("Fig. 20.1 Arclength IHB round the upper fold of the Duffing response", fontsize="medium")
plt.show()
""")
md(r"""
**Fig. 20.1.** The arclength IHB steps (circles) follow the response curve up to the fold at $\Omega \approx 1.258$, turn, and continue down the middle branch. There Hill's method marks the solutions unstable (open circles). The curve (grey) is nvlib's continuation of the same balance, drawn solid where it is stable and dashed where it is not.

## 3. Hill's method: picking the physical exponents

Equation (20.5) has $2n(2H + 1)$ eigenvalues, but only $2n$ Floquet exponents. The rest are copies $\lambda + ik\Omega$. A copy describes the same solution $e^{\lambda t}\mathbf p(t)$ with $e^{ik\Omega t}$ moved from $\mathbf p$ into the exponential, so its eigenvector is the physical one shifted by $k$ harmonics. Copies near the ends of the truncation are inaccurate.

nvlib keeps, from each family of copies, the eigenvalue whose eigenvector is **most centred**: its mean harmonic index $\sum_k k(\lvert p_{+k}\rvert^2 - \lvert p_{-k}\rvert^2)/\sum\lvert p\rvert^2$, over the complex Fourier coefficients, is the smallest in magnitude. A common alternative, "the smallest $\lvert\mathrm{Im}\,\lambda\rvert$", ranks by the eigenvalue alone. It can hesitate between two copies with $\lvert\mathrm{Im}\,\lambda\rvert = \Omega/2$ near a period doubling, and it picks a less accurate copy when an exponent sits near $i\omega_0$ with $\omega_0 > \Omega/2$. The check is the monodromy matrix of Lecture 25, obtained by integrating one period.
""")
code(r"""
mono = nv.harmonic_balance_response(duff.with_params(omega=0.8), (0.8, 2.0), n_harmonics=H1,
                                    stability="floquet", floquet_rtol=1e-10)
hill7 = nv.harmonic_balance_response(duff.with_params(omega=0.8), (0.8, 2.0), n_harmonics=9)
mono7 = nv.harmonic_balance_response(duff.with_params(omega=0.8), (0.8, 2.0), n_harmonics=9,
                                     stability="floquet", floquet_rtol=1e-9)
assert mono.n_points == curve.n_points and mono7.n_points == hill7.n_points
same5 = int(np.sum(mono.stable == curve.stable))
same9 = int(np.sum(mono7.stable == hill7.stable))
assert same9 == hill7.n_points and (~hill7.stable).sum() > 10
mu_gap = np.max(np.abs(np.sort(np.abs(hill7.multipliers), 0) - np.sort(np.abs(mono7.multipliers), 0)))
assert mu_gap < 1e-5
# the exponent at a fold is zero (det K_mc = 0)
sp_up = max(curve.special("fold"), key=lambda s: s.value)
at_fold = nv.solve_harmonic_balance(duff, sp_up.value, n_harmonics=H1, x0=sp_up.u)
lam_fold = np.min(np.abs(at_fold.hill()))
assert lam_fold < 1e-6
""")
code(r"""
# NBVAL_CHECK_OUTPUT
print(f"H = {H1}: Hill and monodromy agree on the stability of {same5} of {curve.n_points} points")
print(f"H = 9: they agree on {same9} of {hill7.n_points} points "
      f"({int((~hill7.stable).sum())} unstable); multipliers within {'1e-5' if mu_gap < 1e-5 else mu_gap}")
print(f"smallest |lambda| at the upper fold: {'< 1e-6' if lam_fold < 1e-6 else lam_fold}")
""")
md(r"""
Here they agree at every point already with five harmonics. They can disagree at a point within about $10^{-6}$ of a fold when $H$ is too small (the 2-DOF chain with $H = 5$ shows one such point): the balance's fold is exact for its own truncation, while the monodromy inherits the truncation error of the state it starts from. With nine harmonics the multipliers agree to $10^{-5}$. Hill's method costs one small eigenvalue problem per point, against an integration over one period for the monodromy.

The spectrum at one point of the middle branch shows the families of copies and the two exponents kept:
""")
code(r"""
k_mid = int(np.flatnonzero(~curve.stable)[len(np.flatnonzero(~curve.stable)) // 2])
mid = curve.solution(k_mid)
kept = mid.hill()
# all eigenvalues of the quadratic problem (20.5), as the companion matrix of the balance
zc = mid.coefficients
J = np.column_stack([(nv.harmonic_balance_residual(duff, mid.Omega, zc + 1e-6 * e, H1)
                      - nv.harmonic_balance_residual(duff, mid.Omega, zc - 1e-6 * e, H1)) / 2e-6
                     for e in np.eye(zc.size)])
L = 2 * H1 + 1
D = np.zeros((L, L))
for k in range(1, H1 + 1):
    D[2 * k - 1, 2 * k], D[2 * k, 2 * k - 1] = k, -k
w, tau = mid.Omega, np.linspace(0, 2 * np.pi, 64, endpoint=False)
E = np.column_stack([np.ones_like(tau)] + [f(k * tau) for k in range(1, H1 + 1) for f in (np.cos, np.sin)])
P = 2 / 64 * E.T
P[0] /= 2
# Delta_1 = 2 omega D + P[q_v .] with q_v = d(-g)/dv = delta, and Delta_2 = I
D1 = 2 * w * D + P @ (0.1 * E)
A = np.block([[np.zeros((L, L)), np.eye(L)], [-J, -D1]])
lam_all = np.linalg.eigvals(A)
assert np.min(np.abs(lam_all[:, None] - kept[None, :]), axis=0).max() < 1e-6
assert kept.real.max() > 0                           # the middle branch: one exponent > 0
""")
code(r"""
fig, ax = plt.subplots(figsize=(6.4, 3.8))
ax.plot(lam_all.real, lam_all.imag / w, ".", color="0.6", label="all eigenvalues of (20.5)")
ax.plot(kept.real, kept.imag / w, "o", color="tab:red", mfc="white", ms=9, label="kept (centred eigenvectors)")
ax.axvline(0, color="k", lw=0.6)
ax.set_xlabel("Re λ")
ax.set_ylabel("Im λ / Ω")
ax.legend(fontsize="small", loc="upper left")
ax.set_title(f"Fig. 20.2 Hill spectrum on the middle branch, Ω = {w:.3f}, H = {H1}", fontsize="medium")
plt.show()
""")
md(r"""
**Fig. 20.2.** The $2(2H + 1) = 22$ eigenvalues of Hill's problem at a point of the unstable middle branch. They come in families spaced by $\Omega$ in the imaginary direction. The two kept are real, one positive and one negative: a saddle, as expected between two folds. Copies far from the centre drift away from the family's real part, where the truncation loses accuracy.

## 4. A two-degree-of-freedom chain with a cubic spring

A chain wall – $k_1$ – $m_1$ – $k_c$ – $m_2$, with $m_1 = m_2 = 1$, $k_1 = k_c = 1$, a cubic term $k_3 x_1^3$ ($k_3 = 0.5$) in the first spring, dampers $c = 0.02$ in both links, and $F\cos\Omega t$ ($F = 0.1$) on the first mass:

$$\mathbf M\ddot{\mathbf x} + \mathbf C\dot{\mathbf x} + \begin{bmatrix}2 & -1\\ -1 & 1\end{bmatrix}\mathbf x + \begin{bmatrix}k_3x_1^3\\ 0\end{bmatrix} = \begin{bmatrix}F\\ 0\end{bmatrix}\cos\Omega t. \tag{20.6}$$

Its linear natural frequencies are $\omega_{1,2} = \sqrt{(3\mp\sqrt5)/2} = 0.618,\ 1.618$. Both modes stretch the cubic spring, so both resonances bend to the right. `nv.ForcedMDOF.chain` builds the matrices and the cubic force with its exact Jacobian.
""")
code(r"""
chain = nv.ForcedMDOF.chain([1, 1], [1, 1], [0.02, 0.02], cubic=[0.5, 0], forcing=[0.1, 0],
                            Omega=0.3)
w_lin = np.sqrt(np.linalg.eigvalsh(chain.stiffness))
assert np.allclose(w_lin, np.sqrt([(3 - 5**0.5) / 2, (3 + 5**0.5) / 2]))
H2 = 5
resp = nv.harmonic_balance_response(chain, (0.3, 2.4), n_harmonics=H2, ds_max=0.065)
assert resp.success and resp.n_dof == 2
folds2 = sorted(sp.value for sp in resp.special("fold"))
assert len(folds2) == 4
assert folds2[0] > w_lin[0] and folds2[2] > w_lin[1]          # hardening: bent to the right
# between the folds of each resonance three solutions, the middle one unstable
for lo, hi in ((folds2[0], folds2[1]), (folds2[2], folds2[3])):
    Wm = 0.5 * (lo + hi)
    assert resp.amplitudes_at(Wm).size == 3 and list(resp.stable_at(Wm)) == [True, False, True]
""")
code(r"""
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 3.8))
for ax, d in ((ax1, 0), (ax2, 1)):
    resp.plot(ax=ax, dof=d, color="tab:blue" if d == 0 else "tab:green", label=f"x{d + 1}, H = {H2}")
    for wl in w_lin:
        ax.axvline(wl, color="0.7", lw=0.8, ls=":")
    ax.set_ylabel(f"max |x{d + 1}(t)|")
    ax.legend(fontsize="small", loc="upper right")
ax1.set_title("Fig. 20.3 (a) first mass", fontsize="medium")
ax2.set_title("(b) second mass", fontsize="medium")
plt.show()
""")
md(r"""
**Fig. 20.3.** Frequency response of the chain (20.6) by harmonic balance with five harmonics: (a) the first mass, (b) the second. Stability is by Hill's method; folds are marked. Both resonances lean to higher frequencies (dotted: linear natural frequencies), each with a pair of folds and an unstable middle branch. Near the first resonance the masses move in phase and $x_2$ is the larger; near the second they move in opposition.

### 4.1 Against shooting, at converged harmonics

On the upper branch of the first resonance ($\Omega = 0.72$, $x_1$ up to about 1.7, where the cubic force is comparable to the linear one) the balance converges geometrically in $H$. With $H = 13$ it matches the periodic orbit found by shooting (`nv.shoot` on `chain.to_system()`) to better than $10^{-6}$. Hill's multipliers match the monodromy of that orbit as well.
""")
code(r"""
ode = chain.to_system()
W4 = 0.72
seed4 = resp.state_at(W4)[-1]
errs = {}
for H in (3, 5, 9, 13):
    sol = nv.solve_harmonic_balance(chain, W4, n_harmonics=H, x0=seed4)
    orbit = nv.shoot(ode.with_params(Omega=W4), sol.state0)
    assert sol.success and orbit.success
    tr = orbit.trajectory(401)
    errs[H] = float(np.max(np.abs(sol.evaluate(tr.t) - tr.x[:2])))
assert errs[13] < 1e-6 and errs[3] > 10 * errs[5] > 100 * errs[9] > 1e4 * errs[13]
mu_hill = np.sort(np.abs(np.exp(sol.hill() * 2 * np.pi / W4)))
mu_shoot = np.sort(np.abs(orbit.floquet.multipliers))
assert np.max(np.abs(mu_hill - mu_shoot)) < 1e-7 and orbit.stable
# at each balance fold (H = 13 there) a multiplier of the shot orbit is +1
fold_mu = []
for sp in resp.special("fold")[:2]:
    s13 = nv.solve_harmonic_balance(chain, sp.value, n_harmonics=13, x0=sp.u.reshape(2, -1))
    orb = nv.shoot(ode.with_params(Omega=sp.value), s13.state0)
    fold_mu.append(float(np.min(np.abs(orb.floquet.multipliers - 1))))
assert max(fold_mu) < 2e-3
""")
code(r"""
# NBVAL_CHECK_OUTPUT
for H, e in errs.items():
    print(f"H = {H:2d}: max |x_HB - x_shoot| = {e:.1e}")
print("folds of the chain (H = 5):", ", ".join(f"{f:.5f}" for f in folds2))
print("Hill vs monodromy multipliers |mu| at H = 13:", " ".join(f"{m:.6f}" for m in mu_hill))
""")
md(r"""
At the five-harmonic folds the shot orbit has a multiplier within $2\times10^{-3}$ of $+1$. The remaining gap is the truncation error of the fold location at $H = 5$; with $H = 9$ the folds agree with the cyclic folds of `nv.continue_periodic_orbits` to $10^{-6}$ (tested in the library's test suite).

### 4.2 Continuation in the forcing amplitude

At a fixed frequency on the first resonance, increasing $F$ makes the response jump. `nv.harmonic_balance_branch` continues the balance in any parameter, here the forcing factor `amplitude`, whose derivative is the forcing vector itself.
""")
code(r"""
W5 = 0.70
fixed = chain.with_params(Omega=W5, amplitude=0.1)             # forcing 0.1 x amplitude
amp = nv.harmonic_balance_branch(fixed, "amplitude", (0.1, 3.0), n_harmonics=H2, ds_max=0.1)
assert amp.success and len(amp.special("fold")) == 2
F_jump = sorted(0.1 * sp.value for sp in amp.special("fold"))
# cross-check: at F = F_up the frequency response has its lower fold at Omega = W5
up = chain.with_params(amplitude=F_jump[1] / 0.1)
resp_up = nv.harmonic_balance_response(up, (0.3, 0.9), n_harmonics=H2, ds_max=0.1)
lower_fold = min(sp.value for sp in resp_up.special("fold"))
assert abs(lower_fold - W5) < 1e-5
""")
code(r"""
# NBVAL_CHECK_OUTPUT
print(f"at Omega = {W5}: folds in the forcing F = {F_jump[0]:.5f} and {F_jump[1]:.5f}")
print(f"frequency response at F = {F_jump[1]:.5f}: lower fold at Omega = {lower_fold:.6f}")
""")
md(r"""
Between the two forcing levels the low- and high-amplitude solutions coexist. Raising $F$ past the upper value makes the small solution disappear at a fold, and the response jumps up. At that forcing level, the frequency response has its lower fold exactly at $\Omega = 0.70$: the two continuations describe the same surface of solutions in $(\Omega, F, \mathbf a)$.

## Explore

The explorer moves the number of harmonics $H$, the forcing $F$ and the coupling spring $k_c$ of the chain (20.6), and the frequency at which the coexisting solutions are compared. Left: the three-harmonic response of the first mass, with the $H$-harmonic solutions at $\Omega$ (circles, filled when Hill says stable) and the 9-harmonic ones (crosses). Right: one period of $x_1$ and $x_2$ with $H$ harmonics against nine. The static figure shows $H = 1$ at $\Omega = 0.72$, where the one-term balance is visibly off on the upper branch.
""")
code(r"""
fig = nv.figures.incremental_hb_figure().render(Omega=0.72, H=1)
""")
md(r"""
**Fig. 20.4.** The chain (20.6) at $\Omega = 0.72$, $F = 0.1$, $k_c = 1$: three coexisting solutions, each with one harmonic (colour) against nine (black dashed). On the two large-amplitude solutions the one-term balance is off by up to 0.3 in displacement, mostly on the second mass.
""")
code(r"""
nv.widgets.incremental_hb_explorer()
""")
md(r"""
## Exercises

### Exercise 1 — The one-term IHB matrix by hand

For the Duffing oscillator with $H = 1$, $x = a\cos\tau + b\sin\tau$, write $\mathbf K_{mc}$ (a $3\times3$ matrix for $c_0, a, b$) from (20.2). Check it against `ihb.jacobian` at the converged one-term solution for $\Omega = 1.2$.
""")
md(r"""
<details><summary>Solution</summary>

With $\tau = \Omega t$, the increment equation is $\Omega^2\Delta x'' + \delta\Omega\Delta x' + (\alpha + 3\beta x^2)\Delta x$. Averaging against $1, \cos\tau, \sin\tau$ uses $\langle x^2\rangle = (a^2 + b^2)/2$, $\langle x^2\cos2\tau\rangle = (a^2 - b^2)/4$ and $\langle x^2\sin2\tau\rangle = ab/2$. The $(a, b)$ block is

$$\begin{bmatrix}\alpha - \Omega^2 + \tfrac34\beta(3a^2 + b^2) & \delta\Omega + \tfrac32\beta ab\\ -\delta\Omega + \tfrac32\beta ab & \alpha - \Omega^2 + \tfrac34\beta(a^2 + 3b^2)\end{bmatrix}.$$

The constant row and column vanish for an odd nonlinearity and a zero mean, except the diagonal entry $\alpha + \tfrac32\beta(a^2 + b^2)$.
</details>
""")
code(r"""
one = nv.incremental_harmonic_balance(duff, 1.2, n_harmonics=1)
_, a1, b1 = one.solution.coefficients
d, al, be, W = 0.1, 1.0, 0.3, 1.2
K_hand = np.array([[al + 1.5 * be * (a1**2 + b1**2), 0, 0],
                   [0, al - W**2 + 0.75 * be * (3 * a1**2 + b1**2), d * W + 1.5 * be * a1 * b1],
                   [0, -d * W + 1.5 * be * a1 * b1, al - W**2 + 0.75 * be * (a1**2 + 3 * b1**2)]])
assert np.max(np.abs(K_hand - one.jacobian)) < 1e-12
print(np.round(one.jacobian, 6))
""", solution=True)
md(r"""
### Exercise 2 — Too few harmonics for Hill

On the upper branch of the chain near its first upper fold, compare Hill's multipliers $|e^{\lambda T}|$ for $H = 3$ and $H = 9$ with those of the shot orbit. Which digits can you trust with three harmonics?
""")
md(r"""
<details><summary>Solution</summary>

With $H = 3$ the multipliers are off in the third or fourth digit; with $H = 9$ they agree to about $10^{-7}$. The exponents converge at the rate of the solution itself, since they are computed from the same truncated Jacobian.
</details>
""")
code(r"""
W_e = 0.76
seed_e = resp.state_at(W_e)[-1]
ref_e = nv.shoot(ode.with_params(Omega=W_e), nv.solve_harmonic_balance(chain, W_e, 9, x0=seed_e).state0)
mu_ref = np.sort(np.abs(ref_e.floquet.multipliers))
gaps = {}
for H in (3, 9):
    s = nv.solve_harmonic_balance(chain, W_e, n_harmonics=H, x0=seed_e)
    gaps[H] = float(np.max(np.abs(np.sort(np.abs(np.exp(s.hill() * 2 * np.pi / W_e))) - mu_ref)))
assert gaps[9] < 1e-6 < gaps[3]
print({H: f"{g:.1e}" for H, g in gaps.items()})
""", solution=True)
md(r"""
### Exercise 3 — A stiffer coupling

Double the coupling spring ($k_c = 2$). How far do the linear natural frequencies move, and do both resonances still have folds at $F = 0.1$ with $H = 3$?
""")
md(r"""
<details><summary>Solution</summary>

$\mathbf K = \begin{bmatrix}3 & -2\\ -2 & 2\end{bmatrix}$ gives $\omega^2 = (5\mp\sqrt{17})/2$, so $\omega_1 = 0.662$ and $\omega_2 = 2.136$. The first mode now stretches the grounded cubic spring more, relative to its amplitude, and the first resonance still bends and folds. The second mode moves the first mass less and its peak is smaller; whether it folds depends on $F$. The code prints the folds found.
</details>
""")
code(r"""
stiff = nv.ForcedMDOF.chain([1, 1], [1, 2], [0.02, 0.02], cubic=[0.5, 0], forcing=[0.1, 0], Omega=0.3)
w2 = np.sqrt(np.linalg.eigvalsh(stiff.stiffness))
assert np.allclose(w2, np.sqrt([(5 - 17**0.5) / 2, (5 + 17**0.5) / 2]))
r2 = nv.harmonic_balance_response(stiff, (0.3, 2.8), n_harmonics=3, ds_max=0.05, stability=None)
f2 = sorted(sp.value for sp in r2.special("fold"))
assert r2.success and len(f2) >= 2 and w2[0] < f2[0] < 1.0
print("linear:", np.round(w2, 4), " folds:", np.round(f2, 4))
""", solution=True)
md(r"""
## Summary

- The incremental harmonic balance of Lau and Cheung linearises the equations of motion about the current Fourier coefficients and averages the increment equation over the harmonics. The result, $\mathbf K_{mc}\Delta\mathbf a = -\mathbf R - \mathbf R_{mc}\Delta\Omega$, is Newton's method on the harmonic-balance residual: the same matrices and the same iterates, with quadratic convergence.
- With an arclength constraint the frequency becomes an unknown, and the iteration passes the folds where $\mathbf K_{mc}$ is singular. It follows the Duffing response onto its unstable middle branch.
- Hill's method gives the stability from the same matrices. Of the $2n(2H + 1)$ eigenvalues we keep the $2n$ with the most centred eigenvectors. It agrees with the monodromy on every point of a converged branch and puts the loss of stability exactly at the balance folds.
- For the 2-DOF chain with a cubic spring both resonances bend and fold. At converged $H$ the balance is the shooting orbit to $10^{-6}$. Continuation in the forcing amplitude and in the frequency describe the same folds.
""")
md(r"""
## References

- Seed document (course outline and lecture plan), Module 3, lecture 10: *Incremental Harmonic Balance method*; Eq. 1.3.9 (Duffing oscillator with strong forcing); reference 10: S. L. Lau, Y. K. Cheung and S. Y. Wu, Incremental harmonic balance method with multiple time scales for aperiodic vibration of nonlinear systems, *Journal of Applied Mechanics* 50(4), 871–876, 1983.
- S. L. Lau and Y. K. Cheung, Amplitude incremental variational principle for nonlinear vibration of elastic systems, *Journal of Applied Mechanics* 48, 959–964, 1981.
- Y. K. Cheung, S. H. Chen and S. L. Lau, Application of the incremental harmonic balance method to cubic non-linearity systems, *Journal of Sound and Vibration* 140(2), 273–286, 1990.
- A. H. Nayfeh and B. Balachandran, *Applied Nonlinear Dynamics*, Wiley, 1995, ch. 6 (harmonic balance, Floquet theory, continuation).
- A. Lazarus and O. Thomas, A harmonic-based method for computing the stability of periodic solutions of dynamical systems, *Comptes Rendus Mécanique* 338, 510–517, 2010.
- M. Krack and J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer, 2019, ch. 3–5.
""")

nb = new_notebook(cells=cells, metadata={
    "kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
    "language_info": {"name": "python"}})
nbformat.write(nb, OUT)
print(OUT)
