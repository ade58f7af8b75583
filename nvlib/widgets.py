"""Interactive figures for class and self-study, built on ipywidgets.

An :class:`Explorer` couples a drawing function ``draw(axes, **values)`` with a set of
controls.  In a notebook, displaying an explorer shows the controls above the figure,
redrawn into an ``Output`` widget as a PNG whenever a control changes (no special
matplotlib backend needed).  Outside a notebook, ``explorer.update(**values)`` redraws
the figure directly -- which is how the benchmarks time a redraw.

ipywidgets is imported only when a widget is built, so ``import nvlib`` stays light.
Sliders default to ``continuous_update=False``: an update that integrates an ODE runs
when the handle is released, not at every pixel.
"""
from __future__ import annotations

import io
import math

import numpy as np

__all__ = ["slider", "damping_slider", "frequency_ratio_slider", "forcing_slider",
           "nonlinearity_slider", "Explorer", "free_response_explorer", "frf_explorer",
           "absorber_explorer", "energy_explorer", "equation_explorer", "EquationExplorer",
           "basin_explorer", "poincare_explorer", "integrator_explorer", "response_curve_explorer",
           "pendulum_truncation_explorer", "spring_pendulum_explorer", "stretched_beam_explorer",
           "action_explorer", "pendulum_absorber_explorer", "cantilever_galerkin_explorer",
           "ordering_explorer", "hopf_normal_form_explorer",
           "straightforward_expansion_explorer", "lindstedt_poincare_explorer",
           "modified_lp_explorer", "multiple_scales_free_explorer", "forced_mms_explorer",
           "higher_order_mms_explorer", "harmonic_balance_explorer",
           "averaging_explorer", "generalized_averaging_explorer",
           "intrinsic_hb_explorer"]


def slider(description, value, min, max, step=None, *, continuous_update=False,
           readout_format=".3g"):
    """A labelled ``FloatSlider`` (``continuous_update=False`` by default)."""
    import ipywidgets as w
    if not (min <= value <= max):
        raise ValueError(f"slider {description!r}: value {value} outside [{min}, {max}].")
    step = (max - min) / 200 if step is None else step
    return w.FloatSlider(value=value, min=min, max=max, step=step, description=description,
                         continuous_update=continuous_update, readout_format=readout_format,
                         style={"description_width": "initial"},
                         layout=w.Layout(width="320px"))


def damping_slider(value=0.1, max=1.0, description="damping ratio ζ", **kw):
    """Slider for a damping ratio in [0, max]."""
    return slider(description, value, 0.0, max, **kw)


def frequency_ratio_slider(value=1.0, max=3.0, description="frequency ratio r = ω/ωn", **kw):
    """Slider for a frequency ratio in [0, max]."""
    return slider(description, value, 0.0, max, **kw)


def forcing_slider(value=1.0, max=2.0, description="force amplitude F", **kw):
    """Slider for a forcing amplitude in [0, max]."""
    return slider(description, value, 0.0, max, **kw)


def nonlinearity_slider(value=0.1, min=-1.0, max=1.0, description="nonlinearity ε", **kw):
    """Slider for a nonlinearity coefficient (may be negative: softening)."""
    return slider(description, value, min, max, **kw)


def _reset_axes(ax):
    """Remove what ``draw`` added but keep the axis and tick objects.

    ``Axes.clear()`` rebuilds every tick, which costs most of a redraw (about 40 ms of a
    two-panel figure); removing the artists keeps a redraw well under the 100 ms budget.
    """
    for artist in (*ax.lines, *ax.collections, *ax.patches, *ax.texts, *ax.images):
        artist.remove()
    if ax.get_legend() is not None:
        ax.get_legend().remove()
    ax.set_title("")
    ax.set_prop_cycle(None)
    ax.set_autoscale_on(True)
    ax.relim()


class Explorer:
    """A figure redrawn from the values of some controls.

    Parameters
    ----------
    draw : callable
        ``draw(axes, **values)`` draws on clean axes (``axes`` is one Axes or an array).
    controls : dict
        ``{name: ipywidgets control}``; ``name`` is the keyword passed to ``draw``.
    nrows, ncols, figsize
        Layout of the figure.
    """

    def __init__(self, draw, controls, *, nrows=1, ncols=1, figsize=(8.0, 3.4)):
        from matplotlib.figure import Figure
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        if not callable(draw):
            raise ValueError("`draw` must be callable as draw(axes, **values).")
        self.draw = draw
        self.controls = dict(controls)
        self.figure = Figure(figsize=figsize, dpi=80)
        self.figure.subplots_adjust(left=0.11, right=0.98, bottom=0.15, top=0.9, wspace=0.3)
        FigureCanvasAgg(self.figure)
        axes = self.figure.subplots(nrows, ncols, squeeze=False)
        self.axes = axes[0, 0] if axes.size == 1 else axes.ravel()
        self._output = None

    @property
    def values(self):
        """Current control values by name."""
        return {name: c.value for name, c in self.controls.items()}

    def update(self, **values):
        """Redraw with the control values, overridden by ``values``; returns the figure."""
        vals = self.values
        vals.update(values)
        for ax in np.atleast_1d(self.axes):
            _reset_axes(ax)
        self.draw(self.axes, **vals)
        return self.figure

    def to_png(self):
        """Render the current figure to PNG bytes (what the widget displays)."""
        buf = io.BytesIO()
        self.figure.canvas.print_png(buf)
        return buf.getvalue()

    def _refresh(self, change=None):
        from IPython.display import Image, display
        self.update()
        png = self.to_png()
        with self._output:
            self._output.clear_output(wait=True)
            display(Image(data=png, format="png"))

    def _control_box(self):
        import ipywidgets as w
        items = list(self.controls.values())
        rows = [w.HBox(items[i:i + 3]) for i in range(0, len(items), 3)]
        return w.VBox(rows)

    def widget(self):
        """The ipywidgets box: controls above the figure."""
        import ipywidgets as w
        if self._output is None:
            self._output = w.Output()
            for c in self.controls.values():
                c.observe(self._refresh, names="value")
            self._refresh()
        return w.VBox([self._control_box(), self._output])

    def _ipython_display_(self):
        from IPython.display import display
        display(self.widget())


# ---------------------------------------------------------------------------------------
# Explorers used in the lectures
# ---------------------------------------------------------------------------------------
def free_response_explorer(m=1.0, k=100.0, t_span=3.0):
    """Lecture 1.1: total response of m x'' + c x' + k x = F sin(omega t) from rest.

    Controls: damping ratio, frequency ratio and force amplitude.  The closed form
    (Eq. 1.1.19) is drawn with its steady-state part, so the transient is the gap.
    """
    from .linear import forced_response, steady_state
    wn = math.sqrt(k / m)
    t = np.linspace(0.0, t_span, 1200)

    def draw(ax, zeta, r, F):
        c = 2 * zeta * math.sqrt(k * m)
        omega = r * wn
        x = forced_response(t, m, c, k, F, omega, 0.0, 0.0)
        ss = steady_state(m, c, k, F, omega)
        ax.plot(t, x, label="total response")
        if np.isfinite(ss.amplitude):
            ax.plot(t, float(ss.amplitude) * np.sin(omega * t - float(ss.phase)), "--",
                    label="steady state")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("x [m]")
        ax.set_title(f"m = {m:g} kg, k = {k:g} N/m, ζ = {zeta:.3g}, ω/ωn = {r:.3g}")
        ax.legend(loc="upper right", fontsize="small")

    controls = {"zeta": damping_slider(0.1, max=2.0), "r": frequency_ratio_slider(0.5),
                "F": forcing_slider(1.0, description="force amplitude F [N]")}
    return Explorer(draw, controls)


def frf_explorer():
    """Lecture 1.2: magnification factor and phase against r for a chosen damping ratio.

    The peak omega_r = omega_n sqrt(1 - 2 zeta^2) and its height are marked while
    zeta < 1/sqrt 2.
    """
    from .linear import magnification_factor, peak_magnification, phase_angle, resonance_frequency
    r = np.linspace(0.0, 3.0, 1201)

    def draw(axes, zeta):
        ax1, ax2 = axes
        ax1.plot(r, magnification_factor(r, zeta))
        if 0 < zeta < 1 / math.sqrt(2):
            rr, pk = resonance_frequency(1.0, zeta), peak_magnification(zeta)
            ax1.plot([rr], [pk], "o", color="tab:red")
            ax1.annotate(f"r = {rr:.3f}, X/X0 = {pk:.3g}", (rr, pk), xytext=(8, -4),
                         textcoords="offset points", fontsize="small")
        ax1.set_ylim(0, 6)
        ax1.set_xlabel("r = ω/ωn")
        ax1.set_ylabel("X / X0")
        ax2.plot(r, np.degrees(phase_angle(r, zeta)))
        ax2.set_ylim(0, 180)
        ax2.set_xlabel("r = ω/ωn")
        ax2.set_ylabel("phase φ [deg]")
        ax1.set_title(f"ζ = {zeta:.3g}")

    return Explorer(draw, {"zeta": damping_slider(0.1, continuous_update=True)}, ncols=2)


def absorber_explorer():
    """Lecture 1.2: primary-mass amplitude with a tuned absorber (Eq. 1.2.20).

    Controls: mass ratio m2/m1, tuning ratio sqrt(k2/m2)/sqrt(k1/m1) and absorber
    damping ratio.  The response without absorber is drawn for reference.
    """
    from matplotlib.ticker import NullLocator
    from .linear import harmonic_response
    r = np.linspace(0.3, 1.8, 900)

    def draw(ax, mu, tuning, zeta2):
        m1, k1 = 1.0, 1.0
        m2 = mu * m1
        k2 = m2 * tuning**2
        c2 = 2 * zeta2 * math.sqrt(k2 * m2)
        M = np.diag([m1, m2])
        C = np.array([[c2, -c2], [-c2, c2]])
        K = np.array([[k1 + k2, -k2], [-k2, k2]])
        X = harmonic_response(M, C, K, [1.0, 0.0], r)
        with np.errstate(divide="ignore"):
            ax.semilogy(r, 1 / np.abs(1 - r**2), color="0.6", lw=1, label="without absorber")
        ax.semilogy(r, np.abs(X[0]), label="primary mass, with absorber")
        ax.axvline(tuning, color="tab:red", lw=0.8, ls=":")
        ax.set_ylim(1e-2, 1e2)
        ax.yaxis.set_minor_locator(NullLocator())     # minor log ticks cost 40 ms a redraw
        ax.set_xlabel("r = ω / √(k1/m1)")
        ax.set_ylabel("k1 X1 / F")
        ax.set_title(f"m2/m1 = {mu:.3g}, tuning = {tuning:.3g}, ζ2 = {zeta2:.3g}")
        ax.legend(fontsize="small", loc="lower left")

    controls = {"mu": slider("mass ratio m2/m1", 0.2, 0.01, 0.5, continuous_update=True),
                "tuning": slider("tuning ωa/ωp", 1.0, 0.6, 1.4, continuous_update=True),
                "zeta2": damping_slider(0.0, max=0.3, description="absorber ζ2",
                                        continuous_update=True)}
    return Explorer(draw, controls)


def energy_explorer(oscillator, xlim, vlim, h=1.0, h_range=None):
    """Lecture 1.3: potential well and the phase curve of one energy level h.

    Parameters
    ----------
    oscillator : ConservativeSDOF (or any planar system with ``potential`` and ``energy``)
    xlim, vlim : (float, float)
    h : float
        Initial energy level.
    """
    from .plotting import plot_energy_contours
    xs = np.linspace(*xlim, 600)
    Fx = oscillator.potential(xs)
    seps = oscillator.separatrix_levels(xlim) if hasattr(oscillator, "separatrix_levels") else []
    lo, hi = h_range if h_range is not None else (float(Fx.min()), float(max(Fx.max(), h)))

    def draw(axes, h):
        ax1, ax2 = axes
        ax1.plot(xs, Fx, color="k")
        ax1.axhline(h, color="tab:orange", label=f"h = {h:.3g}")
        for s in seps:
            ax1.axhline(s, color="tab:red", lw=0.8, ls="--")
        ax1.fill_between(xs, Fx, h, where=Fx <= h, color="tab:orange", alpha=0.2)
        ax1.set_xlabel("x")
        ax1.set_ylabel("potential F(x)")
        ax1.set_ylim(min(lo, h) - 0.1 * (hi - lo), hi + 0.2 * (hi - lo))
        ax1.legend(fontsize="small")
        plot_energy_contours(oscillator.energy, xlim, vlim, [h], ax=ax2, n=241,
                             colors="tab:orange", highlight=seps)
        ax2.set_title("phase curve at level h (red: separatrix)")

    return Explorer(draw, {"h": slider("energy level h", h, lo, hi, continuous_update=True)},
                    ncols=2)


class EquationExplorer(Explorer):
    """Selector over the commonly used equations (1.3.7-1.3.15) with their parameters."""

    def __init__(self, equations=None, n_points=1200):
        import ipywidgets as w
        from .models import COMMON_EQUATIONS
        self.equations = dict(COMMON_EQUATIONS if equations is None else equations)
        self.n_points = n_points
        self.selector = w.Dropdown(options=list(self.equations), description="equation",
                                   layout=w.Layout(width="420px"))
        super().__init__(self._draw, {}, ncols=2, figsize=(9.0, 3.4))
        self._param_box = w.VBox()
        self._build_controls(self.selector.value)

    def _build_controls(self, key):
        model = self.equations[key][0]
        controls = {}
        for spec in model.parameters:
            d = model.params[spec.name]
            span = max(2 * abs(d), 1.0)
            lo = max(spec.low, 0.0) if spec.low > -math.inf else -span
            hi = min(spec.high, lo + 2 * span if lo >= 0 else span)
            controls[spec.name] = slider(spec.name, d, lo, hi)
        self.controls = controls
        if self._output is not None:
            for c in controls.values():
                c.observe(self._refresh, names="value")
            self._param_box.children = [self._control_box()]

    def _draw(self, axes, **values):
        from .simulate import simulate
        model, x0, t_span = self.equations[self.selector.value]
        model = model.with_params(**values)
        # rtol 1e-5 keeps the drawn curve within ~1e-4 of a tight solution (invisible at
        # this size) at half the cost of 1e-7: the redraw stays under 100 ms
        traj = simulate(model, x0, t_span, n_points=self.n_points, rtol=1e-5, atol=1e-8)
        ax1, ax2 = axes
        traj.plot(ax=ax1, lw=0.9)
        half = traj.t >= traj.t[-1] / 2
        ax2.plot(traj.x[0], traj.x[1], color="0.75", lw=0.6)
        ax2.plot(traj.x[0][half], traj.x[1][half], lw=0.9)
        ax2.set_xlabel(traj.states[0])
        ax2.set_ylabel(traj.states[1])
        ax1.set_title(model.name if traj.success else f"{model.name}: {traj.status}")
        ax2.set_title("phase plane (second half darker)")

    def update(self, equation=None, **values):
        if equation is not None and equation != self.selector.value:
            if equation not in self.equations:
                raise ValueError(f"Unknown `equation` {equation!r}; choose from {list(self.equations)}.")
            self.selector.value = equation          # the observer rebuilds live sliders
            if self._output is None:
                self._build_controls(equation)
        return super().update(**values)

    def _on_select(self, change):
        self._build_controls(change["new"])
        self._refresh()

    def widget(self):
        import ipywidgets as w
        if self._output is None:
            self._output = w.Output()
            self.selector.observe(self._on_select, names="value")
            self._build_controls(self.selector.value)
            self._refresh()
        return w.VBox([self.selector, self._param_box, self._output])


def equation_explorer():
    """Lecture 1.3: pick one of Eqs. 1.3.7-1.3.15, set its parameters, see the response."""
    return EquationExplorer()


# ---------------------------------------------------------------------------------------
# Module 5: live basins and Poincare sections (compiled ensemble kernels)
# ---------------------------------------------------------------------------------------
def basin_explorer(n=90, t_span=40.0):
    """Lecture 5.3: basins of the unforced two-well Duffing recomputed as damping changes.

    x'' + delta x' - x + x^3 = 0 on an ``n`` x ``n`` grid of initial conditions in
    [-2, 2]^2, each labelled by the well it settles in (the attractors are the stable
    fixed points (+/-1, 0), found once).  Smaller damping winds the basins into thinner
    spirals.
    """
    from .basins import basin_of_attraction
    from .models import Duffing

    def draw(ax, delta):
        duff = Duffing(delta=delta, alpha=-1.0, beta=1.0)
        basin = basin_of_attraction(duff, (-2, 2), (-2, 2), [[-1.0, 0.0], [1.0, 0.0]], n=n,
                                    t_span=t_span, dt=0.05, tol=0.15)
        basin.plot(ax=ax)
        ax.set_title(f"δ = {delta:.3g}: basin of x = -1 (blue) and x = +1 (orange); "
                     f"unresolved {basin.unresolved_fraction:.1%}", fontsize="small")

    return Explorer(draw, {"delta": slider("damping δ", 0.25, 0.05, 1.0)}, figsize=(5.6, 4.6))


def poincare_explorer(n_points=600, n_transient=100, steps_per_period=100):
    """Lecture 5.3: stroboscopic Poincare section of the forced two-well Duffing.

    x'' + 0.15 x' - x + x^3 = gamma cos(omega t): move gamma through period-1, period
    doubling and the strange attractor (gamma near 0.3 at omega = 1).
    """
    from .maps import StroboscopicMap
    from .models import Duffing

    def draw(ax, gamma, omega):
        duff = Duffing(delta=0.15, alpha=-1.0, beta=1.0, gamma=gamma, omega=omega)
        orbit = StroboscopicMap(duff, steps_per_period).iterate([1.0, 0.0], n_points,
                                                               n_transient=n_transient)
        orbit.plot(ax=ax, s=2.0)
        ax.set_xlim(-2.0, 2.0)
        ax.set_ylim(-1.5, 1.5)
        status = "" if orbit.success else " (escaped)"
        ax.set_title(f"γ = {gamma:.3g}, ω = {omega:.3g}: {n_points} section points{status}",
                     fontsize="small")

    controls = {"gamma": slider("forcing γ", 0.30, 0.01, 0.5),
                "omega": slider("frequency ω", 1.0, 0.5, 1.5)}
    return Explorer(draw, controls, figsize=(5.6, 4.6))


def integrator_explorer(method="rk4", dt=0.25, periods=5):
    """Lecture 28: one fixed-step scheme on x'' + x = 0 against the exact solution.

    Controls: the step h (first control) and the scheme (one of
    :data:`nvlib.numerics.FIXED_STEP_METHODS`).  Left: x(t) of the scheme (its steps as
    dots when there are few) over ``periods`` periods from (x, v) = (1, 0), with the exact
    cos t; right: the energy error E_n - E_0 (E = (x^2 + v^2)/2).  Explicit Euler gains
    energy at every step, RK4 loses a little and turns unstable beyond h = 2 sqrt 2, the
    symplectic schemes keep the error bounded.  The schemes are the hand-written teaching
    versions of :mod:`nvlib.numerics`.
    """
    import ipywidgets as w
    from matplotlib.ticker import MaxNLocator
    from .models import LinearSDOF
    from .numerics import FIXED_STEP_METHODS, fixed_step
    if method not in FIXED_STEP_METHODS:
        raise ValueError(f"`method` must be one of {FIXED_STEP_METHODS}, got {method!r}.")
    if not 1 <= periods <= 20:
        raise ValueError(f"`periods` = {periods!r} is outside the allowed range [1, 20].")
    osc = LinearSDOF(m=1.0, k=1.0)
    t_span = 2 * math.pi * periods
    t_fine = np.linspace(0.0, t_span, 600)

    def draw(axes, dt, method):
        ax1, ax2 = axes
        traj = fixed_step(osc, [1.0, 0.0], t_span, dt, method, max_amplitude=1e12)
        x, v = traj.x
        err = np.abs(x - np.cos(traj.t)).max()
        dE = 0.5 * (x * x + v * v) - 0.5
        ax1.plot(t_fine, np.cos(t_fine), color="0.6", lw=1.2, label="exact cos t")
        ax1.plot(traj.t, x, ".-" if traj.t.size <= 400 else "-", ms=3, lw=0.8, label=method)
        ax1.set_ylim(-2.5, 2.5)
        ax1.set_xlabel("t")
        ax1.set_ylabel("x")
        ax1.legend(loc="lower left", fontsize="small")
        ax1.set_title(y=1.0, label=f"h = {traj.extras['dt']:.3g}: max |x - cos t| = {err:.2g}"
                      + ("" if traj.success else " (escaped)"))
        ax2.plot(traj.t, dE, color="tab:red", lw=1)
        ax2.axhline(0.0, color="0.6", lw=0.8)
        ax2.set_xlabel("t")
        ax2.set_ylabel("energy error E - E0")
        for ax in axes:                   # fewer tick labels: text dominates a redraw
            ax.xaxis.set_major_locator(MaxNLocator(5))
            ax.yaxis.set_major_locator(MaxNLocator(5))
        ax2.set_title(y=1.0, label=f"{traj.nfev} rule calls, final E - E0 = {dE[-1]:.2g}")

    controls = {"dt": slider("step h", dt, 0.05, 3.0, 0.01),
                "method": w.Dropdown(options=list(FIXED_STEP_METHODS), value=method,
                                     description="scheme", layout=w.Layout(width="260px"))}
    return Explorer(draw, controls, ncols=2, figsize=(8.0, 3.4))


def response_curve_explorer(gamma=0.2, delta=0.1, alpha=1.0, beta=0.3, Omega_max=2.5):
    """Lecture 29 (5.2): the Duffing response curve by harmonic balance, with its jumps.

    x'' + delta x' + alpha x + beta x^3 = gamma cos(Omega t).  Controls: forcing amplitude
    gamma and damping delta (alpha, beta fixed).  The one-term harmonic-balance curve of
    :func:`nvlib.harmonic_balance.duffing_frequency_response` is drawn stable solid and
    unstable dashed, with the backbone Omega^2 = alpha + 3 beta a^2 / 4.  At each fold an
    arrow shows where a slow sweep lands: from the fold at the larger Omega a sweep up
    drops to the lower branch, from the other one a sweep down jumps to the upper branch.
    Closed form throughout (no integration), so a redraw takes a few milliseconds.
    """
    from .harmonic_balance import duffing_frequency_response
    from .models import Duffing
    if not 0.01 <= gamma <= 0.5:
        raise ValueError(f"`gamma` = {gamma!r} is outside the allowed range [0.01, 0.5].")
    if not 0.05 <= delta <= 0.6:
        raise ValueError(f"`delta` = {delta!r} is outside the allowed range [0.05, 0.6].")
    if not (alpha > 0 and Omega_max > 0):
        raise ValueError(f"`alpha` and `Omega_max` must be > 0, got {alpha!r}, {Omega_max!r}.")

    def draw(ax, gamma, delta):
        duff = Duffing(delta=delta, alpha=alpha, beta=beta, gamma=gamma)
        fr = duffing_frequency_response(duff, n_points=1200)      # whole curve: no cut-off folds
        top = 1.15 * float(fr.amplitude.max())
        fr.plot(ax=ax, color="k", label="harmonic balance (stable solid, unstable dashed)")
        a = np.linspace(0.0, top, 150)
        with np.errstate(invalid="ignore"):
            ax.plot(np.sqrt(alpha + 0.75 * beta * a**2), a, ":", color="0.5", label="backbone")
        text = []
        for W, a_fold in sorted(fr.jumps):
            amps = fr.amplitudes_at(W)
            if amps.size > 1:
                land = float(amps[np.argmax(np.abs(amps - a_fold))])
                ax.annotate("", xy=(W, land), xytext=(W, a_fold),
                            arrowprops={"arrowstyle": "->", "color": "tab:red", "lw": 1.2})
                text.append(f"{W:.3f} ({'up' if land > a_fold else 'down'})")
            ax.plot([W], [a_fold], "o", color="tab:red", markerfacecolor="white")
        ax.set_xlim(0.0, Omega_max)
        ax.set_ylim(0.0, top)
        ax.legend(loc="upper left", fontsize="small")
        ax.set_title(f"γ = {gamma:.3g}, δ = {delta:.3g}: " + (
            "jumps at Ω = " + ", ".join(text) if text else "no jumps (single-valued curve)"),
            fontsize="medium")

    controls = {"gamma": slider("forcing γ", gamma, 0.01, 0.5),
                "delta": slider("damping δ", delta, 0.05, 0.6)}
    return Explorer(draw, controls, figsize=(6.4, 4.0))


def pendulum_truncation_explorer(theta0=60.0, periods=3.0, g=9.81, l=1.0):
    """Lecture 04 (2.1): the simple pendulum against its cubic and linear truncations.

    Released from rest at theta0: the exact ``theta'' + (g/l) sin theta = 0``
    (:class:`~nvlib.models.Pendulum`), the cubic truncation ``theta'' + (g/l)(theta -
    theta^3/6) = 0`` (a softening :class:`~nvlib.models.Duffing`) and the linear one
    ``theta'' + (g/l) theta = 0``.  Control: the amplitude theta0 in degrees.  Left: the
    three time histories over ``periods`` linear periods T0 = 2 pi sqrt(l/g).  Right: the
    period ratio T/T0 against amplitude -- exact 2K(sin^2(theta0/2))/pi, cubic
    2K(m)/(pi sqrt(1 - theta0^2/6)) with m = -theta0^2/(12 - 2 theta0^2), linear 1 -- with
    the current amplitude marked.  Beyond theta0 = sqrt 6 rad (140.4 deg) the cubic model
    has passed its spurious saddle at theta = sqrt 6 and runs away (integrated until a
    state leaves ``4 + 3 sqrt(g/l)``: above every exact angle and rate).
    """
    from matplotlib.ticker import MaxNLocator
    from .conservative import duffing_free_frequency, pendulum_period
    from .models import Duffing, Pendulum
    from .simulate import simulate
    if not 1.0 <= theta0 <= 179.0:
        raise ValueError(f"`theta0` = {theta0!r} is outside the allowed range [1, 179] deg.")
    if not 0.5 <= periods <= 20:
        raise ValueError(f"`periods` = {periods!r} is outside the allowed range [0.5, 20].")
    if not (g > 0 and l > 0):
        raise ValueError(f"`g` and `l` must be > 0, got {g!r}, {l!r}.")
    w0 = math.sqrt(g / l)
    T0 = 2 * math.pi / w0
    escape = 4.0 + 3.0 * w0       # |theta| < pi and |theta'| < 2 w0 on every exact swing
    models = [(Pendulum(g=g, l=l), "exact  sin θ", "k"),
              (Duffing(delta=0.0, alpha=w0**2, beta=-w0**2 / 6), "cubic  θ − θ³/6", "tab:orange"),
              (Duffing(delta=0.0, alpha=w0**2, beta=0.0), "linear  θ", "tab:blue")]
    t = np.linspace(0.0, periods * T0, 500)
    a_deg = np.linspace(0.5, 179.5, 400)
    a_rad = np.radians(a_deg)
    exact_ratio = pendulum_period(a_rad) / (2 * math.pi)
    ok = a_rad < math.sqrt(6.0) - 1e-3
    ac = a_rad[ok]
    cubic_ratio = 1.0 / duffing_free_frequency(ac, -1.0 / 6.0)        # T/T0 = omega0/omega

    def draw(axes, theta0):
        ax1, ax2 = axes
        a = math.radians(theta0)
        for model, label, color in models:
            tr = simulate(model, [a, 0.0], t[-1], t_eval=t, rtol=1e-7, atol=1e-9,
                          max_amplitude=escape)
            ax1.plot(tr.t / T0, np.degrees(tr.x[0]), color=color, lw=1.2,
                     ls="-" if color == "k" else "--",
                     label=label + ("" if tr.success else " (escapes)"))
        ax1.set_ylim(-1.35 * theta0, 1.35 * theta0)
        ax1.set_xlim(0.0, periods)
        ax1.set_xlabel("t / T0")
        ax1.set_ylabel("θ [deg]")
        ax1.legend(loc="lower left", fontsize="small")
        r_ex = pendulum_period(a) / (2 * math.pi)
        ax1.set_title(f"θ0 = {theta0:.0f}°: exact T/T0 = {r_ex:.4f}", fontsize="medium")
        ax2.plot(a_deg, exact_ratio, color="k")
        ax2.plot(a_deg[ok], cubic_ratio, "--", color="tab:orange")
        ax2.axhline(1.0, color="tab:blue", ls="--", lw=1)
        ax2.axvline(math.degrees(math.sqrt(6.0)), color="tab:orange", ls=":", lw=0.8)
        ax2.plot([theta0], [r_ex], "o", color="k")
        if a < math.sqrt(6.0) - 1e-3:
            rc = 1.0 / duffing_free_frequency(a, -1.0 / 6.0)
            ax2.plot([theta0], [rc], "o", color="tab:orange")
        ax2.set_xlim(0, 180)
        ax2.set_ylim(0.9, 3.0)
        ax2.set_xlabel("amplitude θ0 [deg]")
        ax2.set_ylabel("T / T0 (colours as on the left)")
        for ax in axes:                   # few ticks: new tick labels dominate a redraw
            ax.xaxis.set_major_locator(MaxNLocator(5))
            ax.yaxis.set_major_locator(MaxNLocator(5))

    controls = {"theta0": slider("amplitude θ0 [deg]", theta0, 1.0, 179.0, 1.0)}
    return Explorer(draw, controls, ncols=2, figsize=(9.0, 3.6))


def cantilever_galerkin_explorer(mu=0.0, n_modes=3, n_quad=201, a_max=0.5):
    """Lecture 09 (2.6): Galerkin model of the inextensible cantilever with a tip mass.

    Control: the tip mass ratio mu = M/(rho A L).  Left: the first ``n_modes`` mode
    shapes, normalised with the tip weight (int phi^2 + mu phi(1)^2 = 1), the tip mass
    drawn at x = L.  Right: the first-order backbone of mode 1 against the tip amplitude
    a/L (q = a/phi_1(1)), split into the hardening of the curvature (geometric) term,
    3 alpha_g q^2 / (8 omega^2), and the softening of the axial inertia term,
    -alpha_i q^2 / 4; their sum is kappa_1 q^2 / omega_1
    (:meth:`nvlib.galerkin.ReducedModel.effective_nonlinearity`).  The coefficients come
    from :func:`nvlib.galerkin.reduce_inextensible_cantilever` by quadrature on
    ``n_quad`` Chebyshev points, a few milliseconds per redraw.
    """
    from matplotlib.ticker import MaxNLocator
    from .galerkin import reduce_inextensible_cantilever
    if not 0.0 <= mu <= 5.0:
        raise ValueError(f"`mu` = {mu!r} is outside the allowed range [0, 5].")
    if not 1 <= n_modes <= 5:
        raise ValueError(f"`n_modes` = {n_modes!r} is outside the allowed range [1, 5].")
    if not 0.0 < a_max <= 1.0:
        raise ValueError(f"`a_max` = {a_max!r} is outside the allowed range (0, 1].")
    a = np.linspace(0.0, a_max, 101)

    def draw(axes, mu):
        ax1, ax2 = axes
        model = reduce_inextensible_cantilever(n_modes, mass_ratio=mu, n_quad=n_quad)
        m = model.modes
        ax1.plot(m.xi, m.phi[0].T)
        ax1.axhline(0.0, color="0.6", lw=0.8)
        if mu > 0:
            ax1.plot([1.0], [0.0], "s", color="0.35", ms=4 + 4 * math.sqrt(mu), zorder=3)
        ax1.set_xlim(0.0, 1.08)
        ax1.set_ylim(-2.6, 2.6)
        ax1.set_xlabel("x / L")
        ax1.set_ylabel("mode shapes φ_i")
        ax1.set_title("μ = %.3g: ω = %s" % (mu, ", ".join(f"{v:.4g}" for v in m.frequencies)),
                      fontsize="medium")
        w, tip = m.frequencies[0], m.tip[0, 0]
        ag, ai = model.alpha_geometric[0], model.alpha_inertia[0]
        kappa = model.effective_nonlinearity()[0]
        q2 = (a / tip) ** 2
        geo, ine = 3 * ag * q2 / (8 * w**2), -ai * q2 / 4
        ax2.plot(a, 100 * geo, "--", color="tab:red", label="curvature (hardening)")
        ax2.plot(a, 100 * ine, "--", color="tab:blue", label="axial inertia (softening)")
        ax2.plot(a, 100 * (geo + ine), color="k", lw=2, label="net")
        ax2.axhline(0.0, color="0.6", lw=0.8)
        ax2.set_xlabel("tip amplitude a / L")
        ax2.set_ylabel("mode 1: (ω_NL − ω)/ω [%]")
        ax2.legend(loc="lower left", fontsize="small")
        ax2.set_title(f"α_g = {ag:.4g}, α_i = {ai:.4g}, κ = {kappa:.3g}", fontsize="medium")
        for ax in axes:                   # fewer tick labels: text dominates a redraw
            ax.xaxis.set_major_locator(MaxNLocator(5))
            ax.yaxis.set_major_locator(MaxNLocator(5))

    return Explorer(draw, {"mu": slider("tip mass ratio μ", mu, 0.0, 5.0, 0.05)}, ncols=2,
                    figsize=(9.0, 3.6))


def stretched_beam_explorer(bc="simply-supported", amplitude=1.5, axial_load=0.0, periods=3):
    """Lecture 06 (2.3): free vibration of a beam with mid-plane stretching, one mode.

    The one-mode model of :func:`nvlib.galerkin.reduce_stretched_beam` (deflection in radii
    of gyration r, tau = t sqrt(EI/(rho A L^4))), ``q'' + omega^2 q + Gamma q^3 = 0`` with
    ``omega^2 = lam^4 + P S_11``, released from rest with the largest deflection
    ``amplitude`` = w_max / r, i.e. ``q(0) = Q = amplitude / max abs(phi)``.  Its exact solution
    ``q = Q cn(Omega tau | m)``, ``Omega^2 = omega^2 + Gamma Q^2``,
    ``m = Gamma Q^2 / (2 Omega^2)`` (Woinowsky-Krieger 1950), is drawn against the linear
    ``Q cos(omega tau)`` over ``periods`` linear periods (left: the deflection at the point
    xi* of largest ``abs(phi)``, midspan for the symmetric modes); the right panel shows the
    frequency ratio ``omega_NL / omega = pi Omega / (2 K(m) omega)`` against the amplitude,
    with the first-order law ``1 + 3 Gamma Q^2 / (8 omega^2)``.  Controls: end condition,
    amplitude and the axial pre-load P = N0 L^2 / (EI) (tension > 0; the slider stays
    above the lowest buckling load, -pi^2 for simply supported ends).  Closed form
    throughout (no integration): the numbers take well under a millisecond, the redraw is
    the rendering.
    """
    import ipywidgets as w
    from matplotlib.ticker import MaxNLocator
    from scipy.special import ellipj
    from .conservative import duffing_free_frequency
    from .galerkin import reduce_stretched_beam
    choices = ("simply-supported", "clamped-clamped", "clamped-hinged")
    if bc not in choices:
        raise ValueError(f"`bc` must be one of {choices}, got {bc!r}.")
    if not 0.0 <= amplitude <= 3.0:
        raise ValueError(f"`amplitude` = {amplitude!r} is outside the allowed range [0, 3].")
    if not -8.0 <= axial_load <= 40.0:
        raise ValueError(f"`axial_load` = {axial_load!r} is outside the allowed range [-8, 40].")
    if not 1 <= periods <= 10:
        raise ValueError(f"`periods` = {periods!r} is outside the allowed range [1, 10].")
    beams = {}
    for name in choices:
        model = reduce_stretched_beam(name, 1)
        beams[name] = (float(model.modes.lam[0] ** 4), float(model.modes.slope_gram[0, 0]),
                       float(model.alpha_geometric[0]),
                       float(np.abs(model.modes.phi[0, 0]).max()))
    a_grid = np.linspace(0.0, 3.0, 121)
    s = np.linspace(0.0, float(periods), 600)          # time in linear periods

    def ratio(w2, G, Q):
        return duffing_free_frequency(Q, G, math.sqrt(w2)) / math.sqrt(w2)

    def draw(axes, bc, amplitude, P):
        ax1, ax2 = axes
        lam4, S11, G, phi_max = beams[bc]
        w2 = lam4 + P * S11
        Q = amplitude / phi_max
        W = math.sqrt(w2 + G * Q**2)
        m = G * Q**2 / (2 * W**2)
        tau = s * 2 * math.pi / math.sqrt(w2)
        ax1.plot(s, amplitude * np.cos(2 * math.pi * s), "--", color="0.55", lw=1,
                 label="linear")
        ax1.plot(s, amplitude * ellipj(W * tau, m)[1], color="tab:blue", lw=1.4,
                 label="with stretching")
        ax1.set_xlabel("τ / T_L  (linear periods)")
        ax1.set_ylabel("w(ξ*, τ) / r")
        ax1.set_ylim(-3.3, 4.6)
        ax1.legend(loc="upper right", ncol=2, fontsize="small")
        Qs = a_grid / phi_max
        ax2.plot(a_grid, ratio(w2, G, Qs), color="tab:blue", label="exact (elliptic)")
        ax2.plot(a_grid, 1 + 3 * G * Qs**2 / (8 * w2), "--", color="tab:red",
                 label="first order")
        now = float(ratio(w2, G, Q))
        ax2.plot([amplitude], [now], "o", color="tab:blue", mfc="white")
        ax2.set_xlim(0.0, 3.0)
        ax2.set_ylim(0.98, max(1.5, 1.05 * float(1 + 3 * G * Qs[-1] ** 2 / (8 * w2))))
        ax2.set_xlabel("w_max / r")
        ax2.set_ylabel("ω_NL / ω_L")
        ax2.legend(loc="upper left", fontsize="small")
        for ax in axes:                   # fewer tick labels: text dominates a redraw
            ax.xaxis.set_major_locator(MaxNLocator(4))
            ax.yaxis.set_major_locator(MaxNLocator(4))
        ax1.set_title(f"{bc}, P = {P:.3g}: ω_L = {math.sqrt(w2):.4g}", fontsize="medium")
        ax2.set_title(f"ω_NL/ω_L = {now:.4f} (first order {1 + 3 * G * Q**2 / (8 * w2):.4f})",
                      fontsize="medium")

    controls = {"amplitude": slider("amplitude w_max/r", amplitude, 0.0, 3.0, 0.05),
                "P": slider("pre-load P = N0L²/EI", axial_load, -8.0, 40.0, 0.5),
                "bc": w.Dropdown(options=list(choices), value=bc, description="ends",
                                 layout=w.Layout(width="260px"))}
    return Explorer(draw, controls, ncols=2, figsize=(9.0, 3.4))


def action_explorer(t2=0.8, k=1, theta0=1.0, g=9.81, l=1.0, eta_max=0.4, n_nodes=64):
    """Lecture 07 (2.4): the action of varied paths of a pendulum (Hamilton's principle).

    The true path theta(t) of theta'' + (g/l) sin theta = 0 from (theta0, 0) is integrated
    over [0, t2] (:func:`nvlib.simulate`).  The varied paths theta + eta phi_k with
    ``phi_k = sin(k pi t / t2)`` share its end points (Fig. 1.1.6).  Left: the true path and
    four varied paths.  Right: the action per unit m l^2,
    ``S(eta) = int_0^t2 [(theta' + eta phi_k')^2 / 2 - (g/l)(1 - cos(theta + eta phi_k))] dt``
    (Gauss-Legendre quadrature on ``n_nodes`` points), less S(0), with the quadratic
    ``S''(0) eta^2 / 2`` of the second variation ``S'' = int (phi_k'^2 - (g/l) cos theta
    phi_k^2) dt``.  S is stationary at eta = 0 for every k, t2 and theta0 (the title gives
    the finite-difference slope); it is a minimum only while t2 is short: for small
    oscillations S'' < 0 along phi_1 once t2 > pi sqrt(l/g).

    Controls: the end time t2 (s), the variation shape k (1-4) and the amplitude theta0 (rad).
    """
    import ipywidgets as w
    from matplotlib.ticker import MaxNLocator
    from .models import Pendulum
    from .simulate import simulate
    if not (g > 0 and l > 0 and eta_max > 0):
        raise ValueError(f"`g`, `l` and `eta_max` must be > 0, got {g!r}, {l!r}, {eta_max!r}.")
    if not 8 <= n_nodes <= 400:
        raise ValueError(f"`n_nodes` = {n_nodes!r} is outside the allowed range [8, 400].")
    pend = Pendulum(g=g, l=l)
    gl_x, gl_w = np.polynomial.legendre.leggauss(int(n_nodes))
    etas = np.linspace(-eta_max, eta_max, 81)
    shown = np.array([-1.0, -0.5, 0.5, 1.0]) * eta_max
    t0_small = math.pi * math.sqrt(l / g)

    def draw(axes, t2, k, theta0):
        ax1, ax2 = axes
        k = int(k)
        nodes, weights = (gl_x + 1) * t2 / 2, gl_w * t2 / 2
        fine = np.linspace(0.0, t2, 161)
        times = np.concatenate([fine, nodes])
        order = np.argsort(times)
        traj = simulate(pend, [theta0, 0.0], (0.0, t2), t_eval=times[order], rtol=1e-11,
                        atol=1e-12)
        x = np.empty_like(traj.x)
        x[:, order] = traj.x
        th_f, th_n, om_n = x[0, :fine.size], x[0, fine.size:], x[1, fine.size:]
        kk = k * math.pi / t2
        phi_f = np.sin(kk * fine)
        phi, dphi = np.sin(kk * nodes), kk * np.cos(kk * nodes)

        def action(eta):
            eta = np.atleast_1d(eta)[:, None]
            lag = 0.5 * (om_n + eta * dphi) ** 2 - g / l * (1 - np.cos(th_n + eta * phi))
            return lag @ weights

        S0 = float(action(0.0)[0])
        h = 1e-4
        sp_, sm_ = action([h, -h])
        slope = (sp_ - sm_) / (2 * h)
        second = float((dphi**2 - g / l * np.cos(th_n) * phi**2) @ weights)
        for e in shown:
            ax1.plot(fine, th_f + e * phi_f, color="0.6", lw=0.9)
        ax1.plot(fine, th_f, color="k", lw=1.8, label="true path")
        ax1.plot([0.0, t2], [th_f[0], th_f[-1]], "o", color="tab:red", ms=5)
        ax1.plot([], [], color="0.6", lw=0.9, label=f"varied: θ + η sin(kπt/t2), k = {k}")
        ax1.set_xlabel("t [s]")
        ax1.set_ylabel("θ [rad]")
        ax1.legend(fontsize="x-small", loc="best")
        ax1.set_title(f"θ0 = {theta0:.3g} rad, t2 = {t2:.3g} s (π√(l/g) = {t0_small:.3g} s)",
                      fontsize="medium")
        ax2.plot(etas, action(etas) - S0, color="tab:blue", label="S(η) − S(0)")
        ax2.plot(etas, 0.5 * second * etas**2, "--", color="tab:orange",
                 label="S''(0) η²/2")
        ax2.axhline(0.0, color="0.7", lw=0.8)
        ax2.axvline(0.0, color="0.7", lw=0.8)
        ax2.set_xlabel("η [rad]")
        ax2.set_ylabel("(S − S(0)) / (m l²)  [rad²/s]")
        ax2.legend(fontsize="x-small", loc="upper center" if second > 0 else "lower center")
        kind = "minimum" if second > 0 else "saddle"
        ax2.set_title(f"S'(0) = {slope:.0e}, S''(0) = {second:.3g}: {kind}",
                      fontsize="medium")
        for ax in axes:                   # fewer tick labels: text dominates a redraw
            ax.xaxis.set_major_locator(MaxNLocator(5))
            ax.yaxis.set_major_locator(MaxNLocator(5))

    controls = {"t2": slider("end time t2 [s]", t2, 0.2, 3.0, 0.05),
                "k": w.IntSlider(value=int(k), min=1, max=4, description="variation k",
                                 continuous_update=False, layout=w.Layout(width="260px")),
                "theta0": slider("amplitude θ0 [rad]", theta0, 0.1, 3.0, 0.05)}
    return Explorer(draw, controls, ncols=2, figsize=(9.5, 3.6))


def ordering_explorer(zeta=0.5, alpha=1.0, t_span=120.0):
    """Lecture 10 (2.7): soft (Eq. 1.3.8) against hard (Eq. 1.3.9) forcing at the same eps.

    x'' + x + 2 eps zeta x' + eps alpha x^3 = eps f cos(Omega t) (left, soft) and
    = f cos(Omega t) (right, hard), omega_n = 1.  Controls: the bookkeeping parameter eps,
    the frequency ratio r = Omega / omega_n and the forcing f.  Left: the soft response from
    rest with the one-term harmonic-balance amplitude(s) of
    :func:`nvlib.harmonic_balance.duffing_frequency_response` (dotted): the free
    oscillation of the O(1) problem, whose amplitude the O(eps) balance of damping,
    nonlinearity and forcing sets -- O(1) near Omega = omega_n, O(eps) away from it.
    Right: the hard response started on the forced linear response Lambda cos(Omega t),
    Lambda = f / (omega_n^2 - Omega^2) (dashed), which is its O(1) solution; the title
    gives the largest deviation.  Within 0.1 of ``abs(1 - r^2) = 0`` the hard ordering is not
    valid (Lambda -> infinity) and the right panel says so.

    Both equations are one :class:`~nvlib.models.StronglyForcedDuffing` (the soft one with
    the force eps f), integrated together by :func:`nvlib.integrate_ensemble` (compiled
    RK4, step 0.02: within 1e-6 of :func:`nvlib.simulate` here), so a redraw stays well
    under 100 ms; the first draw compiles the kernel (about 1 s).
    """
    from matplotlib.ticker import MaxNLocator
    from .ensemble import integrate_ensemble
    from .harmonic_balance import duffing_frequency_response
    from .models import Duffing, StronglyForcedDuffing
    if not 0.0 < zeta <= 2.0:
        raise ValueError(f"`zeta` = {zeta!r} is outside the allowed range (0, 2].")
    if not -2.0 <= alpha <= 5.0:
        raise ValueError(f"`alpha` = {alpha!r} is outside the allowed range [-2, 5].")
    if not 10.0 <= t_span <= 1000.0:
        raise ValueError(f"`t_span` = {t_span!r} is outside the allowed range [10, 1000].")
    dt = 0.02
    every = max(1, int(round(t_span / dt / 600)))

    def draw(axes, eps, r, f):
        ax1, ax2 = axes
        hard_ok = abs(1.0 - r * r) >= 0.1
        lam = f / (1.0 - r * r) if hard_ok else 0.0
        model = StronglyForcedDuffing(eps=eps, zeta=zeta, alpha=alpha, f=f, Omega=r)
        run = integrate_ensemble(model, np.array([[0.0, lam], [0.0, 0.0]]), (0.0, t_span), dt,
                                 sample_every=every, params={"f": [eps * f, f]},
                                 max_amplitude=1e3)
        t, xs, xh = run.t, run.x[:, 0, 0], run.x[:, 0, 1]
        ax1.plot(t, xs, lw=0.8, color="tab:blue", label="Eq. 1.3.8 from rest")
        hb = Duffing(delta=2 * eps * zeta, alpha=1.0, beta=eps * alpha, gamma=eps * f, omega=r)
        amps = duffing_frequency_response(hb, Omega_range=(0.0, 4.0),
                                          n_points=600).amplitudes_at(r)
        for i, a in enumerate(amps):
            ax1.axhline(a, color="k", ls=":", lw=1, label="HB amplitude" if i == 0 else None)
            ax1.axhline(-a, color="k", ls=":", lw=1)
        ax1.set_xlabel("t")
        ax1.set_ylabel("x")
        ax1.legend(loc="lower right", fontsize="small")
        text = ", ".join(f"{a:.3g}" for a in amps)
        ax1.set_title(f"soft: force εf = {eps * f:.3g}, HB a = {text}", fontsize="medium")
        if not hard_ok:
            ax2.text(0.5, 0.5, "Ω ≈ ωn: Λ = f/(ωn² − Ω²) → ∞,\nthe hard ordering is not valid",
                     ha="center", va="center", transform=ax2.transAxes)
            ax2.set_title("hard: Eq. 1.3.9", fontsize="medium")
        else:
            x0 = lam * np.cos(r * t)
            ax2.plot(t, xh, lw=0.8, color="tab:red", label="Eq. 1.3.9")
            ax2.plot(t, x0, "--", lw=0.8, color="k", label="O(1): Λ cos Ωt")
            dev = float(np.max(np.abs(xh - x0)))
            ax2.set_title(f"hard: Λ = {lam:.3g}, max |x − Λ cos Ωt| = {dev:.2g}",
                          fontsize="medium")
            ax2.legend(loc="lower right", fontsize="small")
        ax2.set_xlabel("t")
        ax2.set_ylabel("x")
        for ax in axes:                   # few ticks: new tick labels dominate a redraw
            ax.xaxis.set_major_locator(MaxNLocator(5))
            ax.yaxis.set_major_locator(MaxNLocator(5))

    controls = {"eps": slider("bookkeeping ε", 0.1, 0.01, 0.4, 0.01),
                "r": slider("Ω / ωn", 1.0 / 3.0, 0.2, 3.5, 0.01),
                "f": slider("forcing f", 1.0, 0.1, 2.0, 0.05)}
    return Explorer(draw, controls, ncols=2, figsize=(9.0, 3.4))


def spring_pendulum_explorer(ratio=2.0, stretch=0.05, theta0=0.005, t_span=100.0, r0=1.0,
                             dt=0.01):
    """Lecture 05 (2.2): energy exchange of the spring pendulum near the 2:1 resonance.

    The :class:`~nvlib.models.SpringPendulum` of static length ``r0`` (m) with
    omega_r / omega_theta = ``ratio`` (:meth:`~nvlib.models.SpringPendulum.tuned`) starts
    from rest with the spring stretched by ``stretch`` (m) beyond r0 and a small swing seed
    ``theta0`` (rad).  Left: the shares E_r/(E_r + E_theta) and E_theta/(E_r + E_theta) of
    the two linear modes (:meth:`~nvlib.models.SpringPendulum.modal_energies`) over
    ``t_span`` s.  Right: the path of the bob.  The Mathieu band of the first-order theory,
    abs(ratio - 2) < (ratio^2 - 1) stretch / (2 r0), is quoted in the title.  Integrated
    with the compiled fixed-step RK4 of :func:`nvlib.integrate_ensemble` (step ``dt``), so
    a redraw stays well under 100 ms once the kernel is compiled (first draw).
    Controls: the frequency ratio and the initial stretch.
    """
    from matplotlib.ticker import MaxNLocator
    from .ensemble import integrate_ensemble
    from .models import SpringPendulum
    if not 0.0 < theta0 <= 0.5:
        raise ValueError(f"`theta0` = {theta0!r} is outside the allowed range (0, 0.5] rad.")
    if not 1.0 <= t_span <= 400.0:
        raise ValueError(f"`t_span` = {t_span!r} is outside the allowed range [1, 400] s.")
    if not (r0 > 0 and 0 < dt <= 0.05):
        raise ValueError(f"`r0` must be > 0 and `dt` in (0, 0.05] s, got {r0!r}, {dt!r}.")
    every = max(1, int(round(t_span / dt / 2000)))       # about 2000 samples drawn

    def draw(axes, ratio, stretch):
        ax1, ax2 = axes
        pend = SpringPendulum.tuned(ratio, r0=r0)
        run = integrate_ensemble(pend, [r0 + stretch, 0.0, theta0, 0.0], (0.0, t_span), dt,
                                 sample_every=every)
        x = run.x[:, :, 0].T
        e_r, e_th = pend.modal_energies(x)
        total = e_r + e_th
        ax1.plot(run.t, e_r / total, color="tab:blue", lw=1.0, label="spring mode E_r")
        ax1.plot(run.t, e_th / total, color="tab:red", lw=1.0, label="swing mode E_θ")
        ax1.set_xlim(0.0, t_span)
        ax1.set_ylim(-0.02, 1.25)
        ax1.set_xlabel("t [s]")
        ax1.set_ylabel("share of the modal energy")
        ax1.legend(loc="upper center", ncol=2, fontsize="small")
        band = (ratio**2 - 1) * stretch / (2 * r0)
        inside = abs(ratio - 2.0) < band
        ax1.set_title(f"ωr/ωθ = {ratio:.3g}: max swing share {np.nanmax(e_th / total):.2f}; "
                      f"{'inside' if inside else 'outside'} band 2 ± {band:.3f}",
                      fontsize="medium")
        r, th = x[0], x[2]
        ax2.plot(r * np.sin(th), -r * np.cos(th), color="0.3", lw=0.5)
        ax2.set_aspect("equal", adjustable="datalim")
        ax2.set_xlabel("x [m]")
        ax2.set_ylabel("y [m]")
        ax2.set_title(f"bob path, stretch {stretch:.3g} m", fontsize="medium")
        for ax in axes:                   # few ticks: new tick labels dominate a redraw
            ax.xaxis.set_major_locator(MaxNLocator(5))
            ax.yaxis.set_major_locator(MaxNLocator(5))

    controls = {"ratio": slider("tuning ωr/ωθ", ratio, 1.5, 3.0, 0.005),
                "stretch": slider("initial stretch [m]", stretch, 0.01, 0.15, 0.005)}
    return Explorer(draw, controls, ncols=2, figsize=(9.0, 3.6))


def pendulum_absorber_explorer(mu=0.1, tuning=1.0, zeta_a=0.002, theta=0.3, zeta1=0.05):
    """Lecture 08 (2.5): pendulum vibration absorber hung from a forced spring-mass system.

    Linearised equations of the Lagrange derivation (primary mass M on a spring k, bob
    m = mu M on a link of length l, force F sin(Omega t) on the primary mass)::

        [M + m   m l ] [x'']   [c  0 ] [x' ]   [k   0    ] [x]   [F]
        [m l    m l^2] [th''] + [0  c_th] [th'] + [0  m g l ] [th] = [0] sin(Omega t)

    with ``omega_p = sqrt(k/M) = 1``, ``omega_a = sqrt(g/l) = tuning`` (frequencies in units
    of omega_p), ``c = 2 zeta1 sqrt(k M)`` and ``c_th = 2 zeta_a m l^2 omega_a``.  Left:
    k|X1|/F of the primary mass (grey: without the pendulum); the dotted line is the linear
    antiresonance Omega = sqrt(g/l).  The dashed line is the frequency of the free pendulum
    at swing amplitude ``theta``, omega_a pi / (2 K(sin^2(theta/2))): where the nonlinear
    antiresonance moves when the pendulum swings with amplitude theta (lecture 08 checks
    this estimate against simulations).  Right: the pendulum amplitude in units of
    F/(m g), its value at the undamped antiresonance.  Closed form (``harmonic_response``):
    the computation takes a few milliseconds, the redraw about 60 ms.

    Parameters
    ----------
    mu, tuning, zeta_a, theta : float
        Initial slider values: mass ratio m/M in [0.01, 0.5], sqrt(g/l)/omega_p in
        [0.6, 1.4], pivot damping ratio in [0, 0.2], swing amplitude in [0, 1.5] rad.
    zeta1 : float
        Damping ratio of the primary mass, fixed (default 0.05), in [0, 1).
    """
    from matplotlib.ticker import FixedLocator, FormatStrFormatter, NullLocator
    from .conservative import pendulum_period
    from .linear import harmonic_response
    for name, val, lo, hi in (("mu", mu, 0.01, 0.5), ("tuning", tuning, 0.6, 1.4),
                              ("zeta_a", zeta_a, 0.0, 0.2), ("theta", theta, 0.0, 1.5)):
        if not lo <= val <= hi:
            raise ValueError(f"`{name}` = {val!r} is outside the allowed range [{lo}, {hi}].")
    if not 0.0 <= zeta1 < 1.0:
        raise ValueError(f"`zeta1` = {zeta1!r} must lie in [0, 1).")
    r = np.linspace(0.5, 1.6, 800)

    def draw(axes, mu, tuning, zeta_a, theta):
        ax1, ax2 = axes
        m, l, g = mu, 1.0, tuning**2                      # M = k = 1: omega_p = 1
        M = np.array([[1.0 + m, m * l], [m * l, m * l**2]])
        C = np.diag([2 * zeta1, 2 * zeta_a * m * l**2 * tuning])
        K = np.diag([1.0, m * g * l])
        X = harmonic_response(M, C, K, [1.0, 0.0], r)
        w_swing = tuning * 2 * math.pi / pendulum_period(theta)
        ax1.plot(r, 1 / np.abs(1 - r**2 + 2j * zeta1 * r), color="0.6", lw=1,
                 label="without pendulum")
        ax1.plot(r, np.abs(X[0]), label="primary mass, with pendulum")
        ax2.plot(r, np.abs(X[1]) * m * g, color="tab:orange", label="pendulum angle")
        for ax, ticks in ((ax1, [1e-3, 1e-2, 1e-1, 1, 10, 100]), (ax2, [0.1, 1, 10, 100])):
            if ax.get_yscale() != "log":                  # once: log scale, fixed plain ticks
                ax.set_yscale("log")                      # (mathtext and minor log ticks
                ax.yaxis.set_major_locator(FixedLocator(ticks))     # cost most of a redraw)
                ax.yaxis.set_major_formatter(FormatStrFormatter("%g"))
                ax.yaxis.set_minor_locator(NullLocator())
            ax.axvline(tuning, color="tab:red", lw=0.8, ls=":")
            ax.axvline(w_swing, color="tab:red", lw=1.0, ls="--")
            ax.set_xlabel("Ω / ωp")
        ax1.plot([], [], color="tab:red", ls="--", label=f"free pendulum at θ = {theta:.2f} rad")
        ax1.set_ylim(1e-3, 1e2)
        ax2.set_ylim(1e-1, 1e2)
        ax1.set_ylabel("k |X1| / F")
        ax2.set_ylabel("|Θ| m g / F")
        ax1.legend(fontsize="x-small", loc="lower left")
        ax1.set_title(f"μ = {mu:.3g}, √(g/l)/ωp = {tuning:.3g}, ζa = {zeta_a:.3g}",
                      fontsize="medium")
        ax2.set_title(f"swing θ = {theta:.2f}: antiresonance ≈ {w_swing:.4f} ωp",
                      fontsize="medium")

    controls = {"mu": slider("mass ratio m/M", mu, 0.01, 0.5, continuous_update=True),
                "tuning": slider("tuning √(g/l)/ωp", tuning, 0.6, 1.4, continuous_update=True),
                "zeta_a": slider("pendulum ζa", zeta_a, 0.0, 0.2, continuous_update=True),
                "theta": slider("swing θ [rad]", theta, 0.0, 1.5, continuous_update=True)}
    return Explorer(draw, controls, ncols=2, figsize=(8.0, 3.4))


def _hopf_lienard_rule(t, x, p):
    """x'' - (mu + c x^2 - x^4) x' + x = 0 as (x, y = x'); module level, so compiled once."""
    x_, y_ = x
    return (y_, -x_ + (p.mu + p.c * x_ * x_ - x_ * x_ * x_ * x_) * y_)


def hopf_normal_form_explorer(t_span=150.0, mu=0.05, c=-1.0):
    """Lecture 3.9: Hopf normal form of x'' - (mu + c x^2 - x^4) x' + x = 0.

    The origin loses stability at mu = 0 with omega = 1.  The Hopf normal form of
    :func:`nvlib.perturbation.normal_form_hopf`, r' = (mu/2 + c r^2/8) r, has the first
    Lyapunov coefficient l1 = c/8: c < 0 gives a supercritical Hopf bifurcation (a stable
    cycle of radius 2 sqrt(mu/(-c)) for mu > 0), c > 0 a subcritical one (an unstable cycle
    of radius 2 sqrt(-mu/c) for mu < 0).  The quintic damping term -x^4 x' is beyond the
    cubic normal form; it keeps every trajectory bounded and gives the large stable cycle of
    the subcritical case.  Controls: mu in [-0.2, 0.2] and c in [-2, 2].

    Left: phase portrait with six trajectories from (x0, 0), integrated together by
    :func:`nvlib.integrate_ensemble` (compiled RK4, step 0.05, up to ``t_span``), and the
    predicted cycle (solid stable, dashed unstable).  Right: the amplitude-mu diagram of the
    normal form (:meth:`~nvlib.perturbation.HopfNormalForm.plot`), the first-order
    averaging branches including the x^4 term (a^2 = c +/- sqrt(c^2 + 8 mu), thin grey) and,
    at the current mu, the amplitude of each trajectory over its last period (points).  Near
    mu = 0 the trajectories approach the cycle slowly (rate about abs(mu)), so those points
    are not yet converged.  The normal form is derived once when the explorer is built; the
    first draw compiles the kernel (about 1 s), later redraws take a few tens of ms.

    Parameters
    ----------
    t_span : float
        Integration time in s, in [20, 500].
    mu, c : float
        Initial slider values, in [-0.2, 0.2] and [-2, 2].
    """
    import sympy as sp
    from matplotlib.ticker import FixedLocator, NullLocator
    from .ensemble import integrate_ensemble
    from .perturbation import normal_form_hopf
    from .plotting import plot_branch
    from .systems import System
    if not 20.0 <= t_span <= 500.0:
        raise ValueError(f"`t_span` = {t_span!r} is outside the allowed range [20, 500].")
    if not -0.2 <= mu <= 0.2:
        raise ValueError(f"`mu` = {mu!r} is outside the allowed range [-0.2, 0.2].")
    if not -2.0 <= c <= 2.0:
        raise ValueError(f"`c` = {c!r} is outside the allowed range [-2, 2].")
    xs, ys, ms, cs = sp.symbols("x y mu c", real=True)
    hopf = normal_form_hopf((ys, -xs + (ms + cs * xs**2 - xs**4) * ys), (xs, ys), param=ms)
    a_of_c = sp.lambdify(cs, hopf.a)                   # c/8
    d = float(hopf.d)                                  # 1/2
    system = System(_hopf_lienard_rule, states=("x", "y"), params={"mu": mu, "c": c},
                    name="x'' - (mu + c x^2 - x^4) x' + x = 0")
    x_start = np.array([0.05, 0.3, 0.6, 1.0, 1.5, 2.2])
    x0 = np.vstack([x_start, np.zeros_like(x_start)])
    dt, every = 0.05, 4
    n_last = int(round(2 * math.pi / (dt * every))) + 1      # samples of the last period
    mu_grid = np.linspace(-0.2, 0.2, 401)
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]

    def draw(axes, mu, c):
        ax1, ax2 = axes
        run = integrate_ensemble(system.with_params(mu=mu, c=c), x0, (0.0, t_span), dt,
                                 sample_every=every, max_amplitude=50.0)
        X, Y = run.x[:, 0, :], run.x[:, 1, :]
        for j, col in enumerate(colors):
            ax1.plot(X[:, j], Y[:, j], lw=0.6, color=col)
        ax1.plot(X[0], Y[0], "o", ms=3, color="k")
        a = float(a_of_c(c))
        r2 = -d * mu / a if a != 0 else -1.0
        kind = ("degenerate (c = 0): the x⁴ term decides" if a == 0 else
                "supercritical" if a < 0 else "subcritical")
        text = f"μ = {mu:.3g}, c = {c:.3g}: {kind}"
        if r2 > 0:
            r = math.sqrt(r2)
            th = np.linspace(0.0, 2 * math.pi, 200)
            ax1.plot(r * np.cos(th), r * np.sin(th), color="k", lw=1.6,
                     ls="-" if a < 0 else "--")
            text += f", normal-form r = {r:.3f}"
        ax1.plot([0.0], [0.0], "o", ms=5, color="k",
                 markerfacecolor="k" if mu < 0 else "white", zorder=5)
        ax1.set_xlim(-2.6, 2.6)
        ax1.set_ylim(-2.6, 2.6)
        ax1.set_xlabel("x")
        ax1.set_ylabel("y = dx/dt")
        ax1.set_title(text, fontsize="medium")
        hopf.plot(mu_grid, ax=ax2, c=c)
        # first-order averaging with the quintic term: r' = r (mu/2 + c r^2/8 - r^4/16)
        disc = c * c + 8 * mu_grid
        ok = disc >= 0
        root = np.sqrt(np.where(ok, disc, 0.0))
        for sign in (1.0, -1.0):
            s2 = c + sign * root
            good = ok & (s2 > 0)
            if good.any():
                plot_branch(mu_grid[good], np.sqrt(s2[good]), np.full(good.sum(), sign > 0),
                            ax=ax2, color="0.55", lw=0.8,
                            label="averaging with x⁴ term" if sign > 0 else None)
        amp = 0.5 * (np.nanmax(X[-n_last:], axis=0) - np.nanmin(X[-n_last:], axis=0))
        ax2.plot(np.full(amp.size, mu), amp, "o", ms=4, color="tab:red", zorder=6,
                 markerfacecolor="white", label=f"trajectories at t = {t_span:g}")
        ax2.axvline(mu, color="tab:red", lw=0.8, ls=":")
        ax2.set_xlim(-0.2, 0.2)
        ax2.set_ylim(0.0, 2.5)
        for ax, xt, yt in ((ax1, (-2, -1, 0, 1, 2), (-2, -1, 0, 1, 2)),
                           (ax2, (-0.2, -0.1, 0, 0.1, 0.2), (0, 0.5, 1, 1.5, 2, 2.5))):
            ax.xaxis.set_major_locator(FixedLocator(xt))      # fixed ticks: new tick
            ax.yaxis.set_major_locator(FixedLocator(yt))      # labels dominate a redraw
            ax.xaxis.set_minor_locator(NullLocator())
            ax.yaxis.set_minor_locator(NullLocator())
        ax2.set_xlabel("μ")
        ax2.set_ylabel("amplitude")
        keep = [h for h in ax2.get_lines() if h.get_label() in
                ("limit cycle", "averaging with x⁴ term", f"trajectories at t = {t_span:g}")]
        ax2.legend(handles=keep, loc="upper left", fontsize="x-small")
        ax2.set_title(f"first Lyapunov coefficient l1 = c/8 = {a:.3g}", fontsize="medium")

    controls = {"mu": slider("μ", mu, -0.2, 0.2, 0.005),
                "c": slider("cubic coefficient c", c, -2.0, 2.0, 0.05)}
    return Explorer(draw, controls, ncols=2, figsize=(9.0, 3.5))


def _sampled_maxima(t, x):
    """Local maxima of a sampled signal, refined by a parabola through three samples."""
    x = np.asarray(x, dtype=float)
    i = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:])) + 1
    if i.size == 0:
        return np.empty(0), np.empty(0)
    xm, x0, xp = x[i - 1], x[i], x[i + 1]
    den = xm - 2 * x0 + xp
    s = np.where(den < 0, 0.5 * (xm - xp) / np.where(den < 0, den, -1.0), 0.0)
    h = t[1] - t[0]
    return t[i] + s * h, x0 - 0.25 * (xm - xp) * s


def modified_lp_explorer(n_periods=4.0, steps_per_period=200):
    """Lecture 3.3: modified against classical Lindstedt-Poincaré for u'' + u + eps u^3 = 0.

    Controls: ``log10(eps a^2)`` (the strength of the nonlinearity, a = u(0) = 1, u'(0) = 0)
    and the order n (1 to 3).  Left: the frequency divided by sqrt(1 + eps a^2) (which
    tends to 1 for weak and to omega/(sqrt(eps) a) for strong nonlinearity) against
    eps a^2 on a logarithmic axis: exact (pi sqrt(1 + eps a^2) / (2 K(m)),
    m = eps a^2 / (2 (1 + eps a^2))), classical LP of order n (dashed) and modified LP,
    omega^2 = (1 + 3 eps a^2/4)(1 + sum_k delta_k alpha^k) with
    alpha = 3 eps a^2/(4 + 3 eps a^2); the current value is marked.  Right: ``n_periods``
    exact periods of the modified-LP solution sum_k alpha^k u_k(omega t) against the
    numerical solution (compiled RK4 of :func:`nvlib.integrate_ensemble`,
    ``steps_per_period`` steps per period) and their difference.  The derivations are done
    once when the explorer is built (about 1 s, or less when lecture 13 already made them);
    the first draw compiles the integrator kernel.

    Parameters
    ----------
    n_periods : float
        Exact periods shown in the time history, in [1, 20].
    steps_per_period : int
        RK4 steps per exact period, in [50, 2000].
    """
    import ipywidgets as w
    import sympy as sp
    from matplotlib.ticker import FixedFormatter, FixedLocator, MaxNLocator, NullLocator
    from .conservative import duffing_free_frequency
    from .ensemble import integrate_ensemble
    from .models import Duffing
    from .perturbation import (Oscillator, a, eps, lindstedt_poincare,
                               modified_lindstedt_poincare, tau, u)
    if not 1.0 <= n_periods <= 20.0:
        raise ValueError(f"`n_periods` = {n_periods!r} is outside the allowed range [1, 20].")
    if not 50 <= steps_per_period <= 2000:
        raise ValueError(f"`steps_per_period` = {steps_per_period!r} is outside the allowed "
                         "range [50, 2000].")
    duff = Oscillator.from_expression(-u - eps * u**3, name="Duffing")
    orders = (1, 2, 3)
    lp_w, mlp_w, mlp_alpha, mlp_terms = {}, {}, {}, {}
    for k in orders:
        lp = lindstedt_poincare(duff, k)
        m = modified_lindstedt_poincare(duff, k)
        lp_w[k] = sp.lambdify(eps, lp.frequency.subs(a, 1), "numpy")
        mlp_w[k] = sp.lambdify(eps, m.frequency.subs(a, 1), "numpy")
        mlp_alpha[k] = sp.lambdify(eps, m.alpha.subs(a, 1), "numpy")
        mlp_terms[k] = [sp.lambdify(tau, term.subs(a, 1), "numpy") for term in m.terms]

    def exact(x):
        return duffing_free_frequency(1.0, x)          # only x = eps a^2 matters

    X = np.logspace(-2, 4, 300)
    W_exact = exact(X)
    colors = {1: "tab:blue", 2: "tab:orange", 3: "tab:green"}

    def draw(axes, log_eps_a2, order):
        ax1, ax2 = axes
        k = int(order)
        x = 10.0 ** log_eps_a2
        if ax1.get_xscale() != "log":                    # once: log axis, plain fixed ticks
            ax1.set_xscale("log")                        # (mathtext tick labels cost most
            ax1.xaxis.set_major_locator(FixedLocator([1e-2, 1e0, 1e2, 1e4]))  # of a redraw)
            ax1.xaxis.set_major_formatter(FixedFormatter(["10⁻²", "1", "10²", "10⁴"]))
            ax1.xaxis.set_minor_locator(NullLocator())
        scale = np.sqrt(1 + X)
        w_lp = lp_w[k](X)
        ax1.plot(X, W_exact / scale, color="k", lw=2.2, alpha=0.35, label="exact (elliptic)")
        ax1.plot(X, w_lp / scale, "--", color="tab:red", lw=1.2, label=f"classical LP, order {k}")
        ax1.plot(X, mlp_w[k](X) / scale, color=colors[k], lw=1.2,
                 label=f"modified LP, order {k}")
        we, wm, wl = float(exact(x)), float(mlp_w[k](x)), float(lp_w[k](x))
        ax1.axvline(x, color="0.5", lw=0.8, ls=":")
        ax1.plot([x], [we / math.sqrt(1 + x)], "o", color="k", ms=4)
        ax1.set_xlim(1e-2, 1e4)
        ax1.set_ylim(0.6, 1.3)
        ax1.set_xlabel("ε a²  (a = 1)")
        ax1.set_ylabel("ω / √(1 + εa²)")
        ax1.legend(loc="upper left", fontsize="x-small")
        lp_text = f"{wl / we - 1:+.1%}" if wl > 0 else "ω < 0"
        ax1.set_title(f"εa² = {x:.3g}: MLP {wm / we - 1:+.3%}, LP {lp_text}",
                      fontsize="medium")
        ax1.yaxis.set_major_locator(MaxNLocator(5))
        # time history over n_periods exact periods
        T = 2 * np.pi / we
        n_steps = int(round(n_periods * steps_per_period))
        run = integrate_ensemble(Duffing(alpha=1.0, beta=x), [1.0, 0.0],
                                 (0.0, n_periods * T), n_periods * T / n_steps,
                                 sample_every=max(1, n_steps // 400))
        t = run.t
        al = float(mlp_alpha[k](x))
        theta = wm * t
        u_mlp = sum(al**j * f(theta) for j, f in enumerate(mlp_terms[k]))
        u_num = run.x[:, 0, 0]
        ax2.plot(t / T, u_num, color="0.6", lw=2.2, label="numerical (RK4)")
        ax2.plot(t / T, u_mlp, "--", color=colors[k], lw=1.2, label=f"modified LP, order {k}")
        ax2.plot(t / T, u_mlp - u_num, color="tab:red", lw=0.9, label="difference")
        ax2.set_xlim(0.0, n_periods)
        ax2.set_ylim(-1.25, 1.45)
        ax2.set_xlabel("t / T_exact")
        ax2.set_ylabel("u")
        ax2.legend(loc="upper right", ncol=3, fontsize="x-small")
        ax2.set_title(f"α = {al:.4f}: max |difference| = {np.max(np.abs(u_mlp - u_num)):.2g}",
                      fontsize="medium")
        ax2.xaxis.set_major_locator(MaxNLocator(5))
        ax2.yaxis.set_major_locator(MaxNLocator(5))

    controls = {"log_eps_a2": slider("log₁₀(εa²)", 1.0, -2.0, 4.0, 0.05),
                "order": w.IntSlider(value=2, min=1, max=3, description="order n",
                                     continuous_update=False, layout=w.Layout(width="260px"))}
    return Explorer(draw, controls, ncols=2, figsize=(9.5, 3.6))


def multiple_scales_free_explorer(t_max=300.0, dt=0.02):
    """Lecture 3.4: first-order multiple scales for free vibration against the simulation.

    Three oscillators with an added viscous damping 2 eps mu u' (omega0 = 1):
    Duffing u'' + 2 eps mu u' + u + eps u^3 = 0, van der Pol
    u'' + 2 eps mu u' + u = eps (1 - u^2) u' and Rayleigh (Eq. 1.3.11)
    u'' + 2 eps mu u' + u = eps (u' - u'^3).  Controls: eps, mu, the initial amplitude
    a0 (u(0) = a0, u'(0) = 0, so beta(0) = 0) and the system.  Left: the numerical
    solution, its peaks and the slow-flow envelope +/- a(t), where (a, beta) follow the
    modulation equations of :func:`nvlib.perturbation.multiple_scales` (derived once,
    integrated with :func:`nvlib.simulate`); the title gives the limit-cycle amplitude of
    the slow flow.  Right (logarithmic): the error of the envelope at the peaks and the
    error of the first-order solution a cos(t + beta).  The span is 5/eps (within [30, ``t_max``]); the
    full equation is integrated by the compiled RK4 of :func:`nvlib.integrate_ensemble`
    with step ``dt`` (the first draw compiles the kernel, about 2 s).

    Parameters
    ----------
    t_max : float
        Longest time span shown, in [30, 1000].
    dt : float
        RK4 step, in (0, 0.05].
    """
    import ipywidgets as w
    import sympy as sp
    from matplotlib.ticker import FixedFormatter, FixedLocator, MaxNLocator, NullLocator
    from .ensemble import integrate_ensemble
    from .perturbation import Oscillator, eps, multiple_scales, u, v
    from .simulate import simulate
    from .systems import System
    if not 30.0 <= t_max <= 1000.0:
        raise ValueError(f"`t_max` = {t_max!r} is outside the allowed range [30, 1000].")
    if not 0.0 < dt <= 0.05:
        raise ValueError(f"`dt` = {dt!r} is outside the allowed range (0, 0.05].")
    mu = sp.Symbol("mu", nonnegative=True)
    damping = -2 * eps * mu * v
    # (rhs of u'' + u = F, switches of the compiled rule: cubic, van der Pol, Rayleigh)
    specs = {"Duffing": (damping - eps * u**3, (1.0, 0.0, 0.0)),
             "van der Pol": (damping + eps * (1 - u**2) * v, (0.0, 1.0, 0.0)),
             "Rayleigh": (damping + eps * (v - v**3), (0.0, 0.0, 1.0))}
    flows, cycles = {}, {}
    for name, (rhs, _) in specs.items():
        ms = multiple_scales(Oscillator.from_expression(-u + rhs, name=name))
        flows[name] = ms.slow_flow
        lc = ms.slow_flow.limit_cycle_amplitudes
        cycles[name] = sp.lambdify(mu, lc[0], "numpy") if lc else None
    full = System(_free_oscillators_rule, ("u", "v"),
                  {"eps": 0.1, "mu": 0.0, "k3": 1.0, "cv": 0.0, "cr": 0.0},
                  name="free oscillators of lecture 3.4")

    def draw(axes, eps, mu, a0, system):
        ax1, ax2 = axes
        t_span = float(np.clip(5.0 / eps, 30.0, t_max))
        k3, cv, cr = specs[system][1]
        run = integrate_ensemble(full.with_params(eps=eps, mu=mu, k3=k3, cv=cv, cr=cr),
                                 [a0, 0.0], (0.0, t_span), dt, sample_every=1,
                                 max_amplitude=1e3)
        t, x = run.t, run.x[:, 0, 0]
        slow = simulate(flows[system].to_system(eps=eps, mu=mu), [a0, 0.0], t_span, t_eval=t,
                        rtol=1e-9, atol=1e-12)
        amp, beta = slow.x
        tp, up = _sampled_maxima(t, x)
        every = max(1, t.size // 2000)                   # about 2000 points per curve
        ts, xs, amps = t[::every], x[::every], amp[::every]
        ax1.plot(ts, xs, color="0.6", lw=0.5, label="numerical u(t)")
        ax1.plot(tp, up, ".", color="k", ms=2.5, label="numerical peaks")
        ax1.plot(ts, amps, color="tab:blue", lw=1.5, label="slow flow ±a(t)")
        ax1.plot(ts, -amps, color="tab:blue", lw=1.5)
        ax1.set_xlim(0.0, t_span)
        ax1.set_xlabel("t")
        ax1.set_ylabel("u")
        ax1.legend(loc="upper right", fontsize="x-small", ncol=3)
        lc = None
        if cycles[system] is not None:
            with np.errstate(invalid="ignore"):
                lc = float(np.real_if_close(cycles[system](mu)))
        lc_text = (f"limit cycle a = {lc:.4f}" if lc is not None and np.isfinite(lc)
                   and lc > 1e-9 else "no limit cycle")
        ax1.set_title(f"{system}, ε = {eps:.3g}, μ = {mu:.3g}: {lc_text}", fontsize="medium")
        top = max(float(np.max(np.abs(x))), 0.1)
        ax1.set_ylim(-1.3 * top, 1.45 * top)
        ax1.xaxis.set_major_locator(MaxNLocator(5))
        ax1.yaxis.set_major_locator(MaxNLocator(5))
        if ax2.get_yscale() != "log":                    # once: log axis, plain fixed ticks
            ax2.set_yscale("log")
            ax2.yaxis.set_major_locator(FixedLocator([1e-6, 1e-4, 1e-2, 1.0]))
            ax2.yaxis.set_major_formatter(FixedFormatter(["10⁻⁶", "10⁻⁴", "10⁻²", "1"]))
            ax2.yaxis.set_minor_locator(NullLocator())
        err_u = np.abs(x - amp * np.cos(t + beta))[::every]
        err_p = np.abs(up - np.interp(tp, t, amp))
        ax2.plot(ts, np.maximum(err_u, 1e-7), color="0.6", lw=0.5, label="|u − a cos(t + β)|")
        ax2.plot(tp, np.maximum(err_p, 1e-7), ".-", color="tab:red", lw=1.0, ms=3,
                 label="|peak − a(t)|")
        ax2.set_xlim(0.0, t_span)
        ax2.set_ylim(1e-6, 3.0)
        ax2.set_xlabel("t")
        ax2.set_ylabel("error")
        ax2.legend(loc="lower right", fontsize="x-small", ncol=2)
        worst = float(np.max(err_p)) if tp.size else float("nan")
        ax2.set_title(f"max |peak − a| = {worst:.2g}, max |u − u0| = {np.max(err_u):.2g}",
                      fontsize="medium")
        ax2.xaxis.set_major_locator(MaxNLocator(5))

    controls = {"eps": slider("ε", 0.1, 0.01, 0.3, 0.01),
                "mu": slider("damping μ", 0.05, 0.0, 0.5, 0.01),
                "a0": slider("initial amplitude a0", 1.0, 0.1, 3.0, 0.05),
                "system": w.Dropdown(options=list(specs), value="van der Pol",
                                     description="system", layout=w.Layout(width="260px"))}
    return Explorer(draw, controls, ncols=2, figsize=(10.0, 3.6))


def _free_oscillators_rule(t, x, p):
    """u'' = -u + eps(-2 mu v - k3 u^3 + cv (1 - u^2) v + cr (v - v^3)) (lecture 3.4)."""
    u_, v_ = x
    return (v_, -u_ + p.eps * (-2.0 * p.mu * v_ - p.k3 * u_ * u_ * u_
                               + p.cv * (1.0 - u_ * u_) * v_ + p.cr * (v_ - v_ * v_ * v_)))


def _phase_model_breakdown(order, level=0.1):
    """X with E_n(X) = level: E_n = abs(exp(iX) - (Taylor polynomial of degree n of exp(iX))).

    A straightforward expansion of u'' + u + eps u^3 = 0 to O(eps^n) is, for 1 << t, the
    Taylor polynomial in delta t of a cos((1 + delta) t), delta = 3 eps a^2 / 8; its error
    envelope is a E_n(delta t), so it reaches ``level * a`` at eps a^2 t = 8 X / 3.
    """
    from scipy.optimize import brentq

    def envelope(x):
        taylor = sum((1j * x) ** k / math.factorial(k) for k in range(order + 1))
        return abs(np.exp(1j * x) - taylor) - level

    return brentq(envelope, 1e-6, 10.0)


def _plain_log_formatter():
    """Tick labels "1e-4" for a log axis: plain text renders much faster than mathtext."""
    from matplotlib.ticker import FuncFormatter
    return FuncFormatter(lambda y, _: f"1e{int(round(math.log10(y)))}" if y > 0 else "")


def straightforward_expansion_explorer(eps=0.1, a=1.0, order=1, t_span=80.0, dt=0.01):
    """Lecture 3.1: the straightforward expansion of u'' + u + eps u^3 = 0 and its error.

    u = u0 + eps u1 (+ eps^2 u2) from
    :func:`nvlib.perturbation.straightforward_expansion` (u(0) = a, u'(0) = 0), derived
    once when the explorer is built.  Controls: eps, the amplitude a, the order (1 or 2)
    and the time span.  Top: the numerical solution (:func:`nvlib.integrate_ensemble` of
    :class:`~nvlib.models.Duffing` with alpha = 1, beta = eps; compiled RK4 at step ``dt``,
    within about 1e-7 of :func:`nvlib.simulate` over 300 time units) and the expansion.
    Bottom: the error abs(expansion - numerical) on a log scale, the time at which it first
    reaches 0.1 a (red) and the phase-model estimate eps a^2 t = 8 X_n / 3 of that time
    (dotted; X_1 = 0.4485, X_2 = 0.8472: the expansion is the Taylor polynomial of a
    frequency shift, see lecture 11).  The first draw compiles the RK4 kernel (about 1 s).
    """
    import ipywidgets as w
    from matplotlib.ticker import LogLocator, MaxNLocator, NullLocator
    from .ensemble import integrate_ensemble
    from .models import Duffing
    from .perturbation import Oscillator, eps as eps_sym, straightforward_expansion, u
    if not 0.001 <= dt <= 0.05:
        raise ValueError(f"`dt` = {dt!r} is outside the allowed range [0.001, 0.05].")
    if order not in (1, 2):
        raise ValueError(f"`order` must be 1 or 2, got {order!r}.")
    duff = Oscillator.from_expression(-u - eps_sym * u**3, name="Duffing")
    expansions = {k: straightforward_expansion(duff, k).solution_numeric for k in (1, 2)}
    estimate = {k: 8.0 * _phase_model_breakdown(k) / 3.0 for k in (1, 2)}
    model = Duffing(delta=0.0, alpha=1.0, beta=eps)
    colours = {1: "tab:blue", 2: "tab:orange"}

    def draw(axes, eps, a, order, t_span):
        ax1, ax2 = axes
        n_steps = int(round(t_span / dt))
        every = max(1, n_steps // 1200)
        run = integrate_ensemble(model.with_params(beta=eps), np.array([a, 0.0]),
                                 (0.0, t_span), dt, sample_every=every)
        t, ref = run.t, run.x[:, 0, 0]
        approx = expansions[order](t, a, eps=eps)
        err = np.abs(approx - ref)
        ax1.plot(t, ref, color="k", lw=1.0, label="numerical")
        ax1.plot(t, approx, "--", color=colours[order], lw=1.0,
                 label="expansion to " + ("O(ε)", "O(ε²)")[order - 1])
        ax1.set_xlim(0.0, t_span)
        ax1.set_ylim(-1.8 * a, 1.8 * a)
        ax1.set_ylabel("u")
        ax1.legend(loc="lower left", fontsize="small", ncol=2)
        ax2.semilogy(t, np.maximum(err, 1e-12), color=colours[order], lw=0.8,
                     label="abs(expansion − numerical)")
        ax2.axhline(0.1 * a, color="0.5", lw=0.8, ls="--", label="0.1 a")
        t_est = estimate[order] / (eps * a * a)
        if t_est < t_span:
            ax2.axvline(t_est, color="k", ls=":", lw=1.0,
                        label=f"estimate εa²t = {estimate[order]:.2f}")
        hit = np.flatnonzero(err >= 0.1 * a)
        if hit.size:
            t_hit = float(t[hit[0]])
            ax2.axvline(t_hit, color="tab:red", lw=1.0)
            text = f"error reaches 0.1a at t = {t_hit:.1f} (εa²t = {eps * a * a * t_hit:.2f})"
        else:
            text = f"error stays below 0.1a up to t = {t_span:.0f}"
        ax2.set_xlim(0.0, t_span)
        ax2.set_ylim(1e-9 * a, 20.0 * a)
        ax2.set_xlabel("t")
        ax2.set_ylabel("error")
        ax2.legend(loc="lower right", fontsize="small")
        ax1.set_title(f"u'' + u + εu³ = 0, ε = {eps:.3g}, a = {a:.3g}: {text}",
                      fontsize="medium")
        ax1.xaxis.set_major_locator(MaxNLocator(6))
        ax1.yaxis.set_major_locator(MaxNLocator(5))
        ax2.xaxis.set_major_locator(MaxNLocator(6))
        ax2.yaxis.set_major_locator(LogLocator(numticks=5))
        ax2.yaxis.set_major_formatter(_plain_log_formatter())
        ax2.yaxis.set_minor_locator(NullLocator())

    controls = {"eps": slider("ε", eps, 0.01, 0.5, 0.01),
                "a": slider("amplitude a = u(0)", a, 0.2, 2.0, 0.05),
                "order": w.ToggleButtons(options=[("O(ε)", 1), ("O(ε²)", 2)], value=order,
                                         description="order"),
                "t_span": slider("time span", t_span, 10.0, 300.0, 10.0)}
    return Explorer(draw, controls, nrows=2, figsize=(8.0, 4.8))


_ORDER_LABELS = {1: "O(ε)", 2: "O(ε²)", 3: "O(ε³)"}


def _duffing_frequency_exact(x):
    """pi sqrt(1 + x) / (2 K(m)), m = x / (2 (1 + x)): u'' + u + eps u^3 = 0, x = eps a^2 > -1."""
    from .conservative import duffing_free_frequency
    x = np.asarray(x, dtype=float)
    out = np.full(x.shape, np.nan)
    ok = x > -1.0
    if np.any(ok):
        out[ok] = duffing_free_frequency(1.0, x[ok])
    return out


def lindstedt_poincare_explorer(eps=0.5, a=1.0, order=2, system="Duffing, hardening",
                                periods=8.0, dt=0.01):
    """Lecture 3.2: Lindstedt--Poincaré frequency and solution against the exact ones.

    Systems (``u(0) = a``, ``u'(0) = 0``): ``"Duffing, hardening"`` u'' + u + eps u^3 = 0,
    ``"Duffing, softening"`` u'' + u - eps u^3 = 0 (periodic only for eps a^2 < 1) and
    ``"pendulum"`` u'' + sin(sqrt(eps) u) / sqrt(eps) = 0, i.e. theta = sqrt(eps) u, the
    library's :meth:`~nvlib.perturbation.Oscillator.pendulum` with its small-amplitude
    bookkeeping (angular amplitude theta0 = sqrt(eps) a).  The LP results to O(eps^3)
    (:func:`nvlib.perturbation.lindstedt_poincare`) are derived once when the explorer is
    built; orders 1 and 2 are their truncations.  Controls: eps, a, the order and the
    system.  Left: backbone omega(a) at the current eps, exact (elliptic integrals, black)
    and LP of orders 1-3 (the chosen one thick), the current amplitude marked.  Middle:
    u(t) over ``periods`` exact periods, numerical (:func:`nvlib.integrate_ensemble`,
    compiled RK4 at step ``dt``; black) and LP (dashed, the colour of its order).  Right:
    their difference on a log scale, with the relative frequency error in the title.  The
    first draw of each model compiles its RK4 kernel (about 1 s).
    """
    import ipywidgets as w
    import sympy as sp
    from matplotlib.ticker import LogLocator, MaxNLocator, NullLocator
    from .conservative import pendulum_period
    from .ensemble import integrate_ensemble
    from .models import Duffing, Pendulum
    from .perturbation import Oscillator, lindstedt_poincare, u
    from .perturbation import a as a_sym, eps as eps_sym, t as t_sym, tau as tau_sym
    systems = ("Duffing, hardening", "Duffing, softening", "pendulum")
    if system not in systems:
        raise ValueError(f"`system` must be one of {systems}, got {system!r}.")
    if order not in (1, 2, 3):
        raise ValueError(f"`order` must be 1, 2 or 3, got {order!r}.")
    if not 1.0 <= periods <= 40.0:
        raise ValueError(f"`periods` = {periods!r} is outside the allowed range [1, 40].")
    if not 0.001 <= dt <= 0.05:
        raise ValueError(f"`dt` = {dt!r} is outside the allowed range [0.001, 0.05].")
    # the softening oscillator is the hardening one with eps -> -eps: one derivation for both
    results = {"Duffing": lindstedt_poincare(
                   Oscillator.from_expression(-u - eps_sym * u**3, name="Duffing"), 3),
               "pendulum": lindstedt_poincare(Oscillator.pendulum(order=3), 3)}
    sources = {"Duffing, hardening": ("Duffing", eps_sym),
               "Duffing, softening": ("Duffing", -eps_sym), "pendulum": ("pendulum", eps_sym)}
    lambdified = {}

    def lp_fns(name, k):
        """(omega(a, eps), u(t, a, eps)) of LP order k, lambdified on first use."""
        if (name, k) not in lambdified:
            key, e_sub = sources[name]
            lp = results[key]
            freq = 1 + sum(eps_sym**j * c for j, c in enumerate(lp.corrections[:k], 1))
            sol = sum(eps_sym**j * term for j, term in enumerate(lp.terms[:k + 1]))
            freq, sol = freq.subs(eps_sym, e_sub), sol.subs(eps_sym, e_sub)
            sol = sol.subs(tau_sym, freq * t_sym)
            lambdified[name, k] = (sp.lambdify((a_sym, eps_sym), freq, "numpy"),
                                   sp.lambdify((t_sym, a_sym, eps_sym), sol, "numpy"))
        return lambdified[name, k]

    models = {"Duffing, hardening": Duffing(delta=0.0, alpha=1.0, beta=1.0),
              "Duffing, softening": Duffing(delta=0.0, alpha=1.0, beta=-1.0),
              "pendulum": Pendulum(g=1.0, l=1.0, c=0.0)}
    amps = np.linspace(0.0, 2.0, 201)
    colours = {1: "tab:blue", 2: "tab:orange", 3: "tab:green"}

    def exact_frequency(name, e, amp):
        amp = np.asarray(amp, dtype=float)
        if name == "Duffing, hardening":
            return _duffing_frequency_exact(e * amp**2)
        if name == "Duffing, softening":
            return _duffing_frequency_exact(-e * amp**2)
        theta0 = np.sqrt(e) * amp
        out = np.full(theta0.shape, np.nan)
        ok = theta0 < np.pi
        if np.any(ok):
            out[ok] = 2.0 * np.pi / pendulum_period(theta0[ok])
        return out

    def draw(axes, eps, a, order, system):
        ax1, ax2, ax3 = axes
        amps_ex = amps
        if system == "Duffing, softening" and 1.0 / math.sqrt(eps) < amps[-1]:
            a_sep = 1.0 / math.sqrt(eps)            # the separatrix: omega -> 0 logarithmically
            near = a_sep * (1.0 - np.geomspace(1e-2, 1e-12, 40))
            amps_ex = np.concatenate((amps[amps < near[0]], near))
        ax1.plot(exact_frequency(system, eps, amps_ex), amps_ex, color="k", lw=1.6,
                 label="exact / numerical")
        for k in (1, 2, 3):
            w_k = lp_fns(system, k)[0](amps, eps) * np.ones_like(amps)
            ax1.plot(w_k, amps, color=colours[k], lw=2.2 if k == order else 0.9,
                     ls="-" if k == order else "--", label="LP " + _ORDER_LABELS[k])
        w_now = float(exact_frequency(system, eps, np.array([a]))[0])
        w_lp = float(lp_fns(system, order)[0](a, eps))
        ax1.plot([w_lp], [a], "o", color=colours[order])
        ax1.set_xlim(0.0, 2.2)
        ax1.set_ylim(0.0, 2.0)
        ax1.set_xlabel("frequency ω")
        ax1.set_ylabel("amplitude a")
        ax1.legend(loc="upper left", fontsize="x-small")
        ax1.set_title("backbone at this ε", fontsize="medium")
        label = {"pendulum": f"θ0 = √ε a = {np.sqrt(eps) * a:.3g} rad"}.get(
            system, f"εa² = {eps * a * a:.3g}")
        if not np.isfinite(w_now):
            for ax in (ax2, ax3):
                ax.text(0.5, 0.5, "no oscillation: beyond the separatrix\n(εa² ≥ 1)",
                        ha="center", va="center", transform=ax.transAxes)
            ax2.set_title(f"{system}, {label}", fontsize="medium")
            ax3.set_title("", fontsize="medium")
        else:
            ax1.plot([w_now], [a], "o", color="k", markerfacecolor="white")
            t_span = periods * 2 * np.pi / w_now
            n_steps = int(round(t_span / dt))
            every = max(1, n_steps // 1200)
            if system == "pendulum":
                model, scale = models[system], np.sqrt(eps)
            else:
                model, scale = models[system].with_params(beta=eps * models[system].p.beta), 1.0
            run = integrate_ensemble(model, np.array([scale * a, 0.0]), (0.0, t_span), dt,
                                     sample_every=every)
            t, ref = run.t, run.x[:, 0, 0] / scale
            approx = lp_fns(system, order)[1](t, a, eps)
            ax2.plot(t, ref, color="k", lw=1.0, label="numerical")
            ax2.plot(t, approx, "--", color=colours[order], lw=1.0,
                     label="LP " + _ORDER_LABELS[order])
            ax2.set_xlim(0.0, t_span)
            ax2.set_ylim(-1.7 * a, 1.7 * a)
            ax2.set_xlabel("t")
            ax2.set_ylabel("u (LP dashed)")
            ax2.set_title(f"{system}, {label}", fontsize="medium")
            ax3.semilogy(t, np.maximum(np.abs(approx - ref), 1e-12), color=colours[order],
                         lw=0.8)
            ax3.set_xlim(0.0, t_span)
            ax3.set_ylim(1e-9 * a, 10.0 * a)
            ax3.set_xlabel("t")
            ax3.set_ylabel("abs(LP − numerical)")
            ax3.set_title(f"ω error {w_lp / w_now - 1:+.2e} (relative)", fontsize="medium")
            ax3.yaxis.set_major_locator(LogLocator(numticks=5))
            ax3.yaxis.set_major_formatter(_plain_log_formatter())
            ax3.yaxis.set_minor_locator(NullLocator())
        for ax in (ax1, ax2):                 # few ticks: tick labels dominate a redraw
            ax.xaxis.set_major_locator(MaxNLocator(4))
            ax.yaxis.set_major_locator(MaxNLocator(4))
        ax3.xaxis.set_major_locator(MaxNLocator(4))

    controls = {"eps": slider("ε", eps, 0.02, 2.0, 0.02),
                "a": slider("amplitude a = u(0)", a, 0.05, 2.0, 0.05),
                "order": w.ToggleButtons(options=[("O(ε)", 1), ("O(ε²)", 2), ("O(ε³)", 3)],
                                         value=order, description="order"),
                "system": w.Dropdown(options=list(systems), value=system,
                                     description="system")}
    return Explorer(draw, controls, ncols=3, figsize=(11.0, 3.4))


def forced_mms_explorer(f=1.25, mu=0.25, alpha=1.0):
    """Lecture 15 (3.5): multiple-scales response curve of the Duffing primary resonance.

    u'' + 2 eps mu u' + u + eps alpha u^3 = eps f cos(Omega t), Omega = 1 + eps sigma
    (omega0 = 1).  Controls: forcing f, damping mu and nonlinearity alpha (positive:
    hardening, negative: softening).  The first-order result of
    :func:`nvlib.perturbation.multiple_scales` (``resonance="primary"``) is drawn against the
    detuning sigma, which makes it independent of eps: the response curve
    mu^2 + (sigma - 3 alpha a^2/8)^2 = f^2/(4 a^2) with the stability from the slow-flow
    Jacobian (stable solid, unstable dashed), the backbone sigma = 3 alpha a^2/8, the locus
    of vertical tangents mu^2 + (sigma - 3 alpha a^2/8)(sigma - 9 alpha a^2/8) = 0 (grey
    dotted), the peak a_max = f/(2 mu) and the jump points, with arrows to where a slow
    sweep lands.  The title gives a_max and the jump detunings.

    Analytical only: the symbolic derivation and its lambdified functions are built once,
    when the explorer is created, and a redraw evaluates closed forms (about 30 ms).
    Numerical sweeps are not run in the callback (a pair of sweeps takes a few tenths of a
    second after a compilation of 1-2 s); Lecture 15 overlays them on the same curve.
    """
    import sympy as sp
    from .perturbation import Oscillator, multiple_scales
    if not 0.1 <= f <= 1.5:
        raise ValueError(f"`f` = {f!r} is outside the allowed range [0.1, 1.5].")
    if not 0.1 <= mu <= 1.0:
        raise ValueError(f"`mu` = {mu!r} is outside the allowed range [0.1, 1].")
    if not -1.5 <= alpha <= 1.5:
        raise ValueError(f"`alpha` = {alpha!r} is outside the allowed range [-1.5, 1.5].")
    m_s, f_s = sp.symbols("mu f", positive=True)
    sf = multiple_scales(Oscillator.duffing(omega0=1, mu=m_s, f=f_s),
                         resonance="primary").slow_flow
    sf.response_curve(eps=1.0, mu=0.25, alpha=1.0, f=1.0, n_points=50)   # build the lambdas

    def draw(ax, f, mu, alpha):
        rc = sf.response_curve(eps=1.0, mu=mu, alpha=alpha, f=f, n_points=300)
        a_max = f / (2 * mu)
        kap = 3 * alpha / 8
        s_pk = kap * a_max**2
        half = max(4 * mu, 0.5 * abs(s_pk), 1.0)
        lo, hi = min(0.0, s_pk) - half, max(0.0, s_pk) + half
        rc.plot(ax=ax, x="sigma", color="k", label="MMS (stable solid, unstable dashed)")
        a = np.linspace(0.0, 1.1 * a_max, 120)
        disc = kap**2 * a**4 - mu**2
        ok = disc >= 0
        for sgn in (-1, 1):
            ax.plot(np.where(ok, 2 * kap * a**2 + sgn * np.sqrt(np.abs(disc)), np.nan), a,
                    ":", color="0.6", lw=1, label="vertical tangents" if sgn < 0 else None)
        text = []
        for W, a_fold in rc.jumps:
            s_f = W - 1.0                                  # eps = 1: Omega = 1 + sigma
            amps = rc.amplitudes_at(W)
            if amps.size > 1:
                land = float(amps[np.argmax(np.abs(amps - a_fold))])
                ax.annotate("", xy=(s_f, land), xytext=(s_f, a_fold),
                            arrowprops={"arrowstyle": "->", "color": "tab:red", "lw": 1.2})
            ax.plot([s_f], [a_fold], "o", color="tab:red", mfc="white")
            text.append(f"{s_f:.3g}")
        ax.plot([s_pk], [a_max], "s", color="tab:blue", ms=4, zorder=5, label="peak f/(2μ)")
        ax.set_xlim(lo, hi)
        ax.set_ylim(0.0, 1.15 * a_max)
        ax.set_xlabel("detuning σ  (Ω = ω0 + εσ)")
        ax.set_ylabel("amplitude a")
        ax.legend(loc="upper left" if alpha >= 0 else "upper right", fontsize="small")
        kind = "hardening" if alpha > 0 else ("softening" if alpha < 0 else "linear")
        ax.set_title(f"{kind}: a_max = {a_max:.3g}; " + (
            "jumps at σ = " + ", ".join(text) if text else "no jumps"), fontsize="medium")

    controls = {"f": slider("forcing f", f, 0.1, 1.5, 0.05),
                "mu": slider("damping μ", mu, 0.1, 1.0, 0.01),
                "alpha": slider("nonlinearity α", alpha, -1.5, 1.5, 0.05)}
    return Explorer(draw, controls, figsize=(6.4, 4.0))


def higher_order_mms_explorer(mu=0.25, Omega_range=(0.6, 1.8), n_omega=120):
    """Lecture 22 (3.12): first- against second-order multiple scales, with an HB reference.

    u'' + 2 eps mu u' + u + eps alpha u^3 = eps f cos(Omega t) (omega0 = 1).  Controls:
    forcing f, nonlinearity alpha and the bookkeeping eps.  Left: the steady amplitudes of
    :func:`nvlib.perturbation.multiple_scales` at orders 1 (blue) and 2 (red, reconstituted),
    from ``SlowFlow.frequency_sweep``
    on a grid of forcing frequencies (every positive root of the frequency-response
    relation, stable solid, unstable dashed), against the one-term harmonic balance of
    :func:`nvlib.harmonic_balance.duffing_frequency_response` for the same equation
    (black).  Right: the relative error of the stable multiple-scales amplitudes against
    the nearest harmonic-balance amplitude at the same frequency.

    What is precomputed: the two symbolic derivations and their lambdified functions, built
    once when the explorer is created.  A redraw evaluates closed forms and polynomial
    roots only (no integration, no continuation).  The reference is the one-term balance
    (a closed form): over the slider ranges it lies within 1.3 % of the converged
    nine-harmonic balance of :func:`nvlib.harmonic_balance_response` at the peak (Lecture
    22, section 3), far closer than either multiple-scales order.  States of the second-order
    relation above 1.25 times the largest reference amplitude are spurious (Lecture 22,
    section 5) and lie above the axes; the right title gives where they occur.
    """
    import sympy as sp
    from matplotlib.ticker import FixedLocator, MaxNLocator, NullLocator
    from .harmonic_balance import duffing_frequency_response
    from .models import Duffing
    from .perturbation import Oscillator, multiple_scales
    if not 0.05 <= mu <= 1.0:
        raise ValueError(f"`mu` = {mu!r} is outside the allowed range [0.05, 1].")
    lo, hi = (float(x) for x in Omega_range)
    if not 0.0 < lo < 1.0 < hi <= 3.0:
        raise ValueError(f"`Omega_range` must satisfy 0 < low < 1 < high <= 3, "
                         f"got {Omega_range!r}.")
    if not 40 <= int(n_omega) <= 1000:
        raise ValueError(f"`n_omega` = {n_omega!r} is outside the allowed range [40, 1000].")
    al_s, mu_s, f_s = sp.symbols("alpha mu f", positive=True)
    osc = Oscillator.duffing(omega0=1, alpha=al_s, mu=mu_s, f=f_s)
    sf1 = multiple_scales(osc, 1, "primary").slow_flow
    sf2 = multiple_scales(osc, 2, "primary").slow_flow
    W = np.linspace(lo, hi, int(n_omega))
    for sf in (sf1, sf2):                                    # build the lambdified functions
        sf.steady_states(W[:3], eps=0.2, mu=mu, alpha=1.0, f=1.0)

    def one_term_amplitudes(Om, delta, beta, gamma):
        """Positive roots a of the one-term balance at each Omega (rows, NaN-padded)."""
        k0 = Om**2 - 1.0
        c = np.stack([np.full_like(Om, 9 * beta**2 / 16), -1.5 * beta * k0,
                      k0**2 + (delta * Om) ** 2, np.full_like(Om, -gamma**2)], axis=1)
        comp = np.zeros((Om.size, 3, 3))
        comp[:, 0, :] = -c[:, 1:] / c[:, :1]
        comp[:, 1, 0] = comp[:, 2, 1] = 1.0
        r = np.linalg.eigvals(comp)
        ok = (np.abs(r.imag) < 1e-9 * (1 + np.abs(r.real))) & (r.real > 0)
        return np.where(ok, np.sqrt(np.abs(r.real)), np.nan)

    def draw(axes, f, alpha, eps):
        ax1, ax2 = axes
        P = dict(eps=eps, mu=mu, alpha=alpha, f=f)
        duff = Duffing(delta=2 * eps * mu, alpha=1.0, beta=eps * alpha, gamma=eps * f)
        ref = duffing_frequency_response(duff, Omega_range=(lo, hi), n_points=500)
        a_pk = float(ref.amplitude.max())
        top = 1.25 * a_pk
        ref.plot(ax=ax1, color="k", label="harmonic balance (one term)", lw=2.2, alpha=0.45)
        roots = one_term_amplitudes(W, 2 * eps * mu, eps * alpha, eps * f)
        text, spur = [], np.array([])
        for sf, col, name in ((sf1, "tab:blue", "MMS, 1st order"),
                              (sf2, "tab:red", "MMS, 2nd order")):
            sw = sf.steady_states(W, **P)
            sw.plot(ax=ax1, color=col, label=name, max_amplitude=top, lw=1.2)
            Wp, Ap, Sp = sw.points()
            idx = np.searchsorted(W, Wp)
            keep = Sp & (Ap <= top)
            near = np.nanmin(np.abs(roots[idx] - Ap[:, None]), axis=1)
            rel = near[keep] / Ap[keep]
            ax2.semilogy(Wp[keep], np.maximum(rel, 1e-6), ".", ms=3, color=col)
            a_ms = float(Ap[Ap <= top].max()) if np.any(Ap <= top) else np.nan
            text.append(f"{a_ms:.3f}")
            if sf is sf2:
                spur = Wp[Ap > top]
        ax1.set_xlim(lo, hi)
        ax1.set_ylim(0.0, top)
        ax2.legend(*ax1.get_legend_handles_labels(), loc="lower right", fontsize="x-small")
        ax1.set_title(f"largest a: HB {a_pk:.3f}, MMS1 {text[0]}, MMS2 {text[1]}",
                      fontsize="medium")
        ax2.set_xlim(lo, hi)
        ax2.set_ylim(1e-6, 1.0)
        ax2.set_xlabel("forcing frequency Ω")
        ax2.set_ylabel("relative error (stable states)")
        ax2.set_title(f"ε = {eps:.3g}; " + (
            f"MMS2 roots above: Ω {spur.min():.3g}–{spur.max():.3g}"
            if spur.size else "no MMS2 roots above"), fontsize="medium")
        for ax in axes:                    # few ticks: tick labels dominate a redraw
            ax.xaxis.set_major_locator(MaxNLocator(5))
        ax1.yaxis.set_major_locator(MaxNLocator(5))
        ax2.yaxis.set_major_locator(FixedLocator([1e-6, 1e-4, 1e-2, 1.0]))
        ax2.yaxis.set_minor_locator(NullLocator())

    controls = {"f": slider("forcing f", 1.0, 0.2, 2.0, 0.05),
                "alpha": slider("nonlinearity α", 1.0, 0.2, 2.0, 0.05),
                "eps": slider("bookkeeping ε", 0.2, 0.02, 0.4, 0.01)}
    return Explorer(draw, controls, ncols=2, figsize=(9.0, 3.4))


def _averaging_laws_rule(t, x, p):
    """u'' = -u + eps(-2 kv u' - kq u' abs(u') - kc sign(u') + kp (1 - u^2) u') (lecture 3.7)."""
    u_, v_ = x
    return (v_, -u_ + p.eps * (-2.0 * p.kv * v_ - p.kq * v_ * np.abs(v_) - p.kc * np.sign(v_)
                               + p.kp * (1.0 - u_ * u_) * v_))


def averaging_explorer(t_max=300.0, dt=0.02):
    """Lecture 3.7: first-order averaging (Krylov-Bogoliubov) against the simulation.

    Four free oscillators u'' + u = eps F(u, u') (omega0 = 1, coefficient c = 1): viscous
    damping F = -2u', quadratic F = -u' abs(u'), Coulomb friction F = -sign(u') and van der
    Pol F = (1 - u^2) u'.  Controls: eps (the level of damping or self-excitation), the
    law and the initial amplitude a0 (u(0) = a0, u'(0) = 0).  The averaged amplitude is the
    closed form of :meth:`nvlib.perturbation.Averaging.amplitude_history` (derived and
    lambdified once): a0 exp(-eps t), a0 / (1 + 4 eps a0 t / (3 pi)), a0 - 2 eps t / pi
    (zero from t* = pi a0 / (2 eps) on) and 2 / sqrt(1 + (4 / a0^2 - 1) exp(-eps t)).
    Left: the numerical u(t), its exact amplitude sqrt(u^2 + u'^2) (the a of the variation
    of parameters) and the averaged envelope +/- a(t); for Coulomb friction the band
    abs(u) <= eps in which the motion sticks is shaded.  Right (logarithmic): the error of
    the averaged a(t), against the exact amplitude and at the turning points (u' = 0).  The
    span is 5/eps (within [30, ``t_max``]); the equation is integrated by the compiled
    RK4 of :func:`nvlib.integrate_ensemble` with step ``dt`` (the first draw compiles the
    kernel, about 2 s).  A fixed step carries Coulomb friction through the sticking phase
    (the velocity then chatters about zero at the size of the step), where an adaptive
    solver would stall.

    Parameters
    ----------
    t_max : float
        Longest time span shown, in [30, 1000].
    dt : float
        RK4 step, in (0, 0.05].
    """
    import ipywidgets as w
    import sympy as sp
    from matplotlib.ticker import FixedFormatter, FixedLocator, MaxNLocator, NullLocator
    from .ensemble import integrate_ensemble
    from .perturbation import Oscillator, averaging, eps, t
    from .systems import System
    if not 30.0 <= t_max <= 1000.0:
        raise ValueError(f"`t_max` = {t_max!r} is outside the allowed range [30, 1000].")
    if not 0.0 < dt <= 0.05:
        raise ValueError(f"`dt` = {dt!r} is outside the allowed range (0, 0.05].")
    laws = {"viscous": (Oscillator.damped("viscous", omega0=1, c=1), (1.0, 0.0, 0.0, 0.0),
                        "a′ = −εa"),
            "quadratic": (Oscillator.damped("quadratic", omega0=1, c=1), (0.0, 1.0, 0.0, 0.0),
                          "a′ = −4εa²/(3π)"),
            "Coulomb": (Oscillator.damped("coulomb", omega0=1, c=1), (0.0, 0.0, 1.0, 0.0),
                        "a′ = −2ε/π"),
            "van der Pol": (Oscillator.van_der_pol(omega0=1), (0.0, 0.0, 0.0, 1.0),
                            "a′ = εa(1 − a²/4)/2")}
    a0_sym = sp.Symbol("a_0", positive=True)
    envelopes = {}
    for name, (osc, _, _) in laws.items():
        hist = averaging(osc).amplitude_history(a0_sym)
        envelopes[name] = sp.lambdify((t, a0_sym, eps), hist, "numpy")
    full = System(_averaging_laws_rule, ("u", "v"),
                  {"eps": 0.1, "kv": 1.0, "kq": 0.0, "kc": 0.0, "kp": 0.0},
                  name="free oscillators of lecture 3.7")

    def draw(axes, eps, law, a0):
        ax1, ax2 = axes
        t_span = float(np.clip(5.0 / eps, 30.0, t_max))
        kv, kq, kc, kp = laws[law][1]
        run = integrate_ensemble(full.with_params(eps=eps, kv=kv, kq=kq, kc=kc, kp=kp),
                                 [a0, 0.0], (0.0, t_span), dt, sample_every=1,
                                 max_amplitude=1e3)
        tt, x, v = run.t, run.x[:, 0, 0], run.x[:, 1, 0]
        amp = np.hypot(x, v)                              # exact a (omega0 = 1)
        avg = np.broadcast_to(envelopes[law](tt, a0, eps), tt.shape).astype(float)
        # turning points: u' changes sign; the time and u there by linear interpolation
        i = np.flatnonzero(v[:-1] * v[1:] < 0)
        s = v[i] / (v[i] - v[i + 1])
        tp, up = tt[i] + s * (tt[i + 1] - tt[i]), np.abs(x[i] + s * (x[i + 1] - x[i]))
        text = laws[law][2]
        if law == "Coulomb":
            avg = np.maximum(avg, 0.0)
            t_stop = math.pi * a0 / (2 * eps)
            stuck = np.flatnonzero(up <= eps)             # friction holds: abs(u) <= eps c / omega0^2
            if stuck.size:
                tp, up = tp[: stuck[0] + 1], up[: stuck[0] + 1]
            ax1.axhspan(-eps, eps, color="tab:orange", alpha=0.2, lw=0,
                        label="sticking band abs(u) ≤ ε")
            ax1.axvline(t_stop, color="tab:blue", ls=":", lw=1)
            text += f", stops near t* = πa0/(2ε) = {t_stop:.3g}"
        elif law == "van der Pol":
            text += ", limit cycle a = 2"
        elif law == "viscous":
            text += f", a(t_span) = {avg[-1]:.3g}"
        else:
            text += f", a halves at t = 3π/(4εa0) = {3 * math.pi / (4 * eps * a0):.3g}"
        every = max(1, tt.size // 1200)                   # about 1200 points per curve
        ts = tt[::every]
        ax1.plot(ts, x[::every], color="0.5", lw=0.6, label="numerical u(t)")
        ax1.plot(ts, amp[::every], color="k", lw=0.8, label="exact a = √(u² + u′²)")
        ax1.plot(ts, avg[::every], color="tab:blue", lw=1.5, ls="--", label="averaged ±a(t)")
        ax1.plot(ts, -avg[::every], color="tab:blue", lw=1.5, ls="--")
        ax1.set_xlim(0.0, t_span)
        top = max(float(np.max(np.abs(x))), 0.1)
        ax1.set_ylim(-1.3 * top, 1.55 * top)
        ax1.set_xlabel("t")
        ax1.set_ylabel("u")
        ax1.legend(loc="upper right", fontsize="x-small", ncol=2)
        ax1.set_title(f"{law}, ε = {eps:.3g}: {text}", fontsize="medium")
        ax1.xaxis.set_major_locator(MaxNLocator(5))
        ax1.yaxis.set_major_locator(MaxNLocator(5))
        if ax2.get_yscale() != "log":                    # once: log axis, plain fixed ticks
            ax2.set_yscale("log")
            ax2.yaxis.set_major_locator(FixedLocator([1e-6, 1e-4, 1e-2, 1.0]))
            ax2.yaxis.set_major_formatter(FixedFormatter(["10⁻⁶", "10⁻⁴", "10⁻²", "1"]))
            ax2.yaxis.set_minor_locator(NullLocator())
        err = np.abs(amp - avg)[::every]
        err_p = np.abs(up - np.interp(tp, tt, avg))
        ax2.plot(ts, np.maximum(err, 1e-7), color="0.5", lw=0.6, label="|exact a − averaged a|")
        ax2.plot(tp, np.maximum(err_p, 1e-7), ".", color="tab:red", ms=3,
                 label="at the turning points")
        ax2.set_xlim(0.0, t_span)
        ax2.set_ylim(1e-7, 3.0)
        ax2.set_xlabel("t")
        ax2.set_ylabel("error of the averaged amplitude")
        ax2.legend(loc="lower right", fontsize="x-small", ncol=2)
        worst_p = float(np.max(err_p)) if tp.size else float("nan")
        ax2.set_title(f"max error {np.max(err):.2g} (ε = {eps:.3g}), at turning points "
                      f"{worst_p:.2g}", fontsize="medium")
        ax2.xaxis.set_major_locator(MaxNLocator(5))

    controls = {"eps": slider("ε (damping / self-excitation)", 0.1, 0.01, 0.3, 0.01),
                "law": w.Dropdown(options=list(laws), value="quadratic", description="law",
                                  layout=w.Layout(width="260px")),
                "a0": slider("initial amplitude a0", 1.0, 0.1, 3.0, 0.05)}
    return Explorer(draw, controls, ncols=2, figsize=(10.0, 3.6))


def generalized_averaging_explorer(eps_max=1.0, n_table=20):
    """Lecture 3.8: van der Pol's limit cycle by generalized (second-order KBM) averaging.

    u'' + u = eps (1 - u^2) u'.  :func:`nvlib.perturbation.averaging` with ``order=2`` gives
    the cycle a = 2, omega = 1 - eps^2/16 and the first correction u1(a, psi), so that
    u = 2 cos psi + eps u1(2, psi) + O(eps^2).  When the explorer is built, :func:`nvlib.shoot`
    finds the cycle at ``n_table`` values of eps in [0.05, ``eps_max``] (each from the
    previous one); the period and the turning point are interpolated in eps between
    them (cubic spline).  Control: eps.  Left: the frequency of the cycle by shooting
    against first order (omega = 1), second order (1 - eps^2/16) and the known
    fourth-order expansion 1 - eps^2/16 + 17 eps^4/3072.  Right: the cycle in the phase
    plane (one period from the interpolated turning point by :func:`nvlib.simulate`)
    against the first-order circle of radius 2 and the second-order curve
    (2 cos psi + eps u1, -2 sin psi + eps du1/dpsi); the title gives the largest distance of
    the numerical cycle from each.

    Parameters
    ----------
    eps_max : float
        Largest eps of the table and the slider, in [0.3, 2].
    n_table : int
        Number of shooting solutions, in [5, 60].
    """
    import sympy as sp
    from matplotlib.ticker import MaxNLocator
    from scipy.interpolate import CubicSpline
    from .models import VanDerPol
    from .perturbation import Oscillator, a, averaging, beta, eps, t
    from .shooting import shoot
    from .simulate import simulate
    if not 0.3 <= eps_max <= 2.0:
        raise ValueError(f"`eps_max` = {eps_max!r} is outside the allowed range [0.3, 2].")
    if not (isinstance(n_table, (int, np.integer)) and 5 <= n_table <= 60):
        raise ValueError(f"`n_table` = {n_table!r} must be an integer in [5, 60].")
    kbm = averaging(Oscillator.van_der_pol(omega0=1), 2)
    ((a_cycle, w_cycle),) = kbm.limit_cycle()
    psi = sp.Symbol("psi", real=True)
    u1 = kbm.corrections[1].subs({t: psi, beta: 0}).subs(a, a_cycle)
    u1_f = sp.lambdify(psi, u1, "numpy")
    du1_f = sp.lambdify(psi, sp.diff(u1, psi), "numpy")
    w2_f = sp.lambdify(eps, w_cycle, "numpy")
    A = float(a_cycle)
    eps_tab = np.linspace(0.05, eps_max, int(n_table))
    periods, peaks = [], []
    guess, T = [A, 0.0], 2 * math.pi
    for e in eps_tab:
        orbit = shoot(VanDerPol(omega0=1.0, eps=float(e)), guess, period_guess=T,
                      phase_index="v", rtol=1e-11, atol=1e-12)
        if not orbit.success:
            raise RuntimeError(f"shooting failed at eps = {e:.3g}: {orbit.message}")
        guess, T = orbit.x0, orbit.period
        periods.append(T)
        peaks.append(float(orbit.x0[0]))
    w_tab = 2 * math.pi / np.array(periods)
    period_of = CubicSpline(eps_tab, np.array(periods))
    peak_of = CubicSpline(eps_tab, np.array(peaks))
    e_fine = np.linspace(0.0, eps_max, 200)
    w_fine = np.concatenate([[1.0], 2 * math.pi / period_of(e_fine[1:])])
    w_low = float(min(w_tab.min(), w2_f(eps_max))) - 0.004
    ps = np.linspace(0.0, 2 * math.pi, 721)[:-1]           # closed curve: no repeated point

    def draw(axes, eps):
        ax1, ax2 = axes
        e = float(np.clip(eps, eps_tab[0], eps_tab[-1]))
        Tn = float(period_of(e))
        w_num, w2 = 2 * math.pi / Tn, float(w2_f(e))
        ax1.plot(e_fine, w_fine, color="k", lw=1.2, label="shooting (spline)")
        ax1.plot(eps_tab, w_tab, "o", color="k", ms=3, mfc="white")
        ax1.plot(e_fine, np.ones_like(e_fine), color="0.6", ls="--", lw=1,
                 label="1st order: ω = 1")
        ax1.plot(e_fine, w2_f(e_fine), color="tab:blue", lw=1.4, label="2nd order: 1 − ε²/16")
        ax1.plot(e_fine, w2_f(e_fine) + 17 * e_fine**4 / 3072, ":", color="tab:red", lw=1.2,
                 label="+ 17ε⁴/3072")
        ax1.plot([e], [w_num], "o", color="tab:blue", ms=6)
        ax1.set_xlim(0.0, eps_max)
        ax1.set_ylim(w_low, 1.0 + 0.06 * (1.0 - w_low))
        ax1.set_xlabel("ε")
        ax1.set_ylabel("frequency ω of the limit cycle")
        ax1.legend(loc="lower left", fontsize="x-small")
        ax1.set_title(f"ε = {e:.3g}: ω = {w_num:.6f}, 1 − ε²/16 = {w2:.6f}",
                      fontsize="medium")
        cyc = simulate(VanDerPol(omega0=1.0, eps=e), [float(peak_of(e)), 0.0], (0.0, Tn),
                       n_points=361, rtol=1e-9, atol=1e-11)
        xn, vn = cyc.x
        u2, v2 = A * np.cos(ps) + e * u1_f(ps), -A * np.sin(ps) + e * du1_f(ps)

        def distance(xc, vc):
            # largest distance of the cycle from the closed polygon (xc, vc): nearest vertex,
            # then the exact distance to its two segments (a vertex alone errs by half a
            # segment, about 1e-2 here)
            j = np.argmin((xn[:, None] - xc[None, :]) ** 2 + (vn[:, None] - vc[None, :]) ** 2,
                          axis=1)
            best = np.full(xn.size, np.inf)
            for k0, k1 in ((j - 1, j), (j, j + 1)):
                k0, k1 = k0 % xc.size, k1 % xc.size
                ex, ey = xc[k1] - xc[k0], vc[k1] - vc[k0]
                s = np.clip(((xn - xc[k0]) * ex + (vn - vc[k0]) * ey) / (ex**2 + ey**2), 0.0, 1.0)
                best = np.minimum(best, np.hypot(xn - xc[k0] - s * ex, vn - vc[k0] - s * ey))
            return float(best.max())

        d1 = abs(float(np.max(np.abs(np.hypot(xn, vn) - A))))
        d2 = distance(u2, v2)
        ax2.plot(xn, vn, color="k", lw=2.2, label="shooting (nv.simulate)")
        closed = np.append(ps, ps[0])
        ax2.plot(A * np.cos(closed), -A * np.sin(closed), color="0.6", ls="--", lw=1,
                 label="1st order: circle a = 2")
        ax2.plot(np.append(u2, u2[0]), np.append(v2, v2[0]), color="tab:blue", lw=1.2,
                 label="2nd order: 2cosψ + εu₁")
        ax2.set_aspect("equal", adjustable="box")
        ax2.set_xlim(-3.3, 3.3)
        ax2.set_ylim(-2.8, 3.8)
        ax2.set_xlabel("u")
        ax2.set_ylabel("u′")
        ax2.legend(loc="upper right", fontsize="x-small")
        ax2.set_title(f"distance from the cycle: 1st {d1:.2g}, 2nd {d2:.2g}",
                      fontsize="medium")
        for ax in axes:
            ax.xaxis.set_major_locator(MaxNLocator(5))
            ax.yaxis.set_major_locator(MaxNLocator(5))

    controls = {"eps": slider("ε", 0.3, 0.05, eps_max, 0.01)}
    return Explorer(draw, controls, ncols=2, figsize=(10.0, 4.0))


def harmonic_balance_explorer(delta=0.2, alpha=1.0, beta=1.0, H_ref=21):
    """Lecture 16 (3.6): multi-harmonic balance of the forced Duffing oscillator against H.

    x'' + delta x' + alpha x + beta x^3 = gamma cos(Omega t).  Controls: the number of
    harmonics H, the forcing gamma and the forcing frequency Omega.  Left: the one-term
    response curve of :func:`nvlib.harmonic_balance.duffing_frequency_response` (grey;
    stable solid, unstable dashed) with the largest displacement max abs(x(t)) of every
    H-harmonic solution at Omega (circles) and of the converged ``H_ref``-harmonic one
    (crosses).  Right: one period of each solution, H harmonics (colour) against ``H_ref``
    (black dashed), with the largest difference in the title: it falls geometrically as H
    grows.

    Each coexisting solution is found by :func:`nvlib.solve_harmonic_balance` started from
    the one-term closed form (amplitude and phase), once with H and once with ``H_ref``
    harmonics.  Nothing is integrated; a redraw solves at most six small balance problems
    by Newton's method (a few ms each) and evaluates closed forms.
    """
    from matplotlib.ticker import MaxNLocator
    import ipywidgets as w
    from .harmonic_balance import duffing_frequency_response, solve_harmonic_balance
    from .models import Duffing
    if not 0.02 <= delta <= 1.0:
        raise ValueError(f"`delta` = {delta!r} is outside the allowed range [0.02, 1].")
    if not (alpha > 0 and 0.0 <= beta <= 5.0):
        raise ValueError(f"need alpha > 0 and 0 <= beta <= 5, got alpha={alpha!r}, beta={beta!r}.")
    if not 9 <= int(H_ref) <= 41:
        raise ValueError(f"`H_ref` = {H_ref!r} is outside the allowed range [9, 41].")
    H_ref = int(H_ref)
    colours = ("tab:blue", "tab:red", "tab:green")

    def guesses(duff, W, H):
        """One-term amplitudes at W with their phases, as coefficient vectors of size 2H+1."""
        fr = duffing_frequency_response(duff, Omega_range=(0.0, 4.0), n_points=600)
        out = []
        g = duff.p.gamma
        for a in fr.amplitudes_at(W):
            kappa = W**2 - alpha - 0.75 * beta * a**2
            den = kappa**2 + (delta * W) ** 2
            z = np.zeros(2 * H + 1)
            z[1], z[2] = -g * kappa / den, g * delta * W / den
            out.append(z)
        return fr, out

    def draw(axes, H, gamma, Omega):
        ax1, ax2 = axes
        H = int(round(H))
        duff = Duffing(delta=delta, alpha=alpha, beta=beta, gamma=gamma, omega=Omega)
        fr, z_ref = guesses(duff, Omega, H_ref)
        fr.plot(ax=ax1, color="0.55", label="one-term HB")
        ax1.axvline(Omega, color="0.7", lw=0.8, ls=":")
        t = np.linspace(0.0, 2 * np.pi / Omega, 241)
        worst, n_found = 0.0, 0
        for k, z in enumerate(z_ref):
            ref = solve_harmonic_balance(duff, Omega, n_harmonics=H_ref, x0=z)
            sol = solve_harmonic_balance(duff, Omega, n_harmonics=H, x0=ref)
            if not (ref.success and sol.success):
                continue
            n_found += 1
            col = colours[k % 3]
            u_ref, u_H = ref.evaluate(t), sol.evaluate(t)
            worst = max(worst, float(np.max(np.abs(u_H - u_ref))))
            ax1.plot([Omega], [sol.max_amplitude], "o", color=col, mfc="white", ms=7, zorder=5)
            ax1.plot([Omega], [ref.max_amplitude], "x", color="k", ms=6, zorder=6)
            ax2.plot(t, u_H, color=col, lw=1.6, label=f"H = {H}" if k == 0 else None)
            ax2.plot(t, u_ref, "--", color="k", lw=0.9, label=f"H = {H_ref}" if k == 0 else None)
        top = 1.15 * max(float(fr.amplitude.max()), 1e-6)
        ax1.set_xlim(0.0, 4.0)
        ax1.set_ylim(0.0, top)
        ax1.set_ylabel("amplitude (one term) / max |x| (○, ×)")
        ax1.legend(loc="upper left", fontsize="x-small")
        ax1.set_title(f"γ = {gamma:.3g}, Ω = {Omega:.3g}: {n_found} solution(s)",
                      fontsize="medium")
        ax2.set_xlabel("t over one period")
        ax2.set_ylabel("x")
        if n_found:
            ax2.legend(loc="upper right", fontsize="x-small")
        ax2.set_title(f"H = {H}: max |x_H − x_{H_ref}| = {worst:.1e}", fontsize="medium")
        for ax in axes:                    # few ticks: tick labels dominate a redraw
            ax.xaxis.set_major_locator(MaxNLocator(5))
            ax.yaxis.set_major_locator(MaxNLocator(5))

    controls = {"H": w.IntSlider(value=1, min=1, max=9, description="harmonics H",
                                 continuous_update=False, layout=w.Layout(width="260px")),
                "gamma": slider("forcing γ", 2.0, 0.1, 3.0, 0.05),
                "Omega": slider("frequency Ω", 1.6, 0.3, 3.5, 0.01)}
    return Explorer(draw, controls, ncols=2, figsize=(9.0, 3.4))


def intrinsic_hb_explorer(q=0.5, mu_max=0.3, n_table=10):
    """Lecture 3.11: the Hopf limit cycle by intrinsic multiple-scale harmonic balance.

    x'' - (mu - x^2) x' + x + q x^2 = 0 (a van der Pol type Hopf bifurcation at mu = 0 with
    a quadratic stiffness).  :func:`nvlib.perturbation.intrinsic_harmonic_balance` gives the
    amplitude equation, the cycle amplitude a(mu), its frequency and the orbit
    x(theta), x'(theta) at orders 2, 3 and 4 (precomputed when the explorer is built, with
    :func:`nvlib.shoot` at ``n_table`` values of mu in (0, ``mu_max``], each from the
    previous one; periods and sampled orbits are interpolated in mu by cubic splines).
    Controls: mu and the order.  Left: the cycle in the phase plane (one period of each
    shooting solution sampled by :func:`nvlib.simulate`, interpolated in mu point by point)
    against the IMSHB orbit.
    Right: bifurcation diagram (first-harmonic amplitude against mu; stable solid,
    unstable dashed) with the shooting amplitudes and the current mu marked.

    Parameters
    ----------
    q : float
        Quadratic stiffness coefficient, in [0, 1].
    mu_max : float
        Largest mu of the slider, in [0.1, 0.5].
    n_table : int
        Number of shooting solutions, in [5, 40].
    """
    import ipywidgets as w
    import sympy as sp
    from matplotlib.ticker import MaxNLocator
    from scipy.interpolate import CubicSpline
    from .perturbation import Oscillator, eps, intrinsic_harmonic_balance, u, v
    from .plotting import plot_branch
    from .shooting import shoot
    from .simulate import simulate
    if not 0.0 <= q <= 1.0:
        raise ValueError(f"`q` = {q!r} is outside the allowed range [0, 1].")
    if not 0.1 <= mu_max <= 0.5:
        raise ValueError(f"`mu_max` = {mu_max!r} is outside the allowed range [0.1, 0.5].")
    if not (isinstance(n_table, (int, np.integer)) and 5 <= n_table <= 40):
        raise ValueError(f"`n_table` = {n_table!r} must be an integer in [5, 40].")
    x, y, m = sp.symbols("x y mu", real=True)
    qq = sp.nsimplify(q, rational=True)
    rhs = (y, -x - qq * x**2 + (m - x**2) * y)
    orders = (2, 3, 4)
    res = {N: intrinsic_harmonic_balance(rhs, N, states=(x, y), param=m) for N in orders}
    system = Oscillator.from_expression(-u + eps * ((m - u**2) * v - qq * u**2)).to_system
    mu_tab = np.linspace(mu_max / n_table, mu_max, int(n_table))
    periods, amps, xs, ys = [], [], [], []
    guess, T = None, 2 * math.pi
    for mv in mu_tab:
        s = system(eps=1.0, mu=float(mv))
        if guess is None:
            guess = [float(res[4].waveform([0.0], float(res[4].amplitude_numeric(mu=mv)),
                                           mu=float(mv))[0, 0]), 0.0]
        orbit = shoot(s, guess, period_guess=T, phase_index=1, rtol=1e-10, atol=1e-12)
        if not orbit.success:
            raise RuntimeError(f"shooting failed at mu = {mv:.3g}: {orbit.message}")
        guess, T = orbit.x0, orbit.period
        tr = simulate(s, orbit.x0, T, t_eval=np.linspace(0, T, 241), rtol=1e-10, atol=1e-12)
        amps.append(abs(np.fft.rfft(tr.x[0][:-1])[1]) * 2 / 240)
        periods.append(T)
        xs.append(tr.x[0])
        ys.append(tr.x[1])
    period_of = CubicSpline(mu_tab, periods)
    orbit_of = CubicSpline(mu_tab, np.array([xs, ys]), axis=1)
    mu_fine = np.concatenate([np.linspace(-0.3 * mu_max, 0.0, 30, endpoint=False),
                              np.linspace(0.0, mu_max, 91)])
    curves = {}
    for N in orders:
        with np.errstate(invalid="ignore"):
            curves[N] = np.array([res[N].amplitude_numeric(mu=float(mv)) if mv >= 0
                                  else np.nan for mv in mu_fine])
    same_as = {N: [M for M in orders if sp.simplify(res[M].amplitude[0]
                                                    - res[N].amplitude[0]) == 0]
               for N in orders}
    th = np.linspace(0.0, 2 * math.pi, 241)
    colors = {2: "tab:blue", 3: "tab:green", 4: "tab:red"}

    def draw(axes, mu, order):
        ax1, ax2 = axes
        mv = float(np.clip(mu, mu_tab[0], mu_tab[-1]))
        r = res[order]
        amp = float(r.amplitude_numeric(mu=mv))
        Tn = float(period_of(mv))
        xn, yn = orbit_of(mv)
        xa, ya = r.waveform(th, amp, mu=mv)
        ax1.plot(xn, yn, color="k", lw=2.2, label="shooting + nv.simulate")
        ax1.plot(xa, ya, color=colors[order], lw=1.3, label=f"IMSHB, order {order}")
        ax1.plot([0.0], [0.0], "o", color="k", mfc="white", ms=5, label="equilibrium")
        lim = 1.25 * math.sqrt(mu_max) * 2
        ax1.set_xlim(-lim, lim)
        ax1.set_ylim(-lim, lim)
        ax1.set_aspect("equal", adjustable="box")
        ax1.set_xlabel("x")
        ax1.set_ylabel("x′")
        ax1.legend(loc="upper right", fontsize="x-small")
        w_a = float(r.limit_cycle_frequency_numeric(mu=mv))
        ax1.set_title(f"μ = {mv:.3f}: ω = {w_a:.5f} (IMSHB), {2 * math.pi / Tn:.5f} (num.)",
                      fontsize="medium")
        pos = mu_fine > 0
        plot_branch(mu_fine, np.zeros_like(mu_fine), ~pos, ax=ax2, color="k")
        drawn = set()
        for N in sorted(orders, key=lambda k: k == order):      # current order on top
            if N in drawn:
                continue
            group = same_as[N]               # orders with the same amplitude: one curve
            drawn.update(group)
            ok = np.isfinite(curves[N])
            names = ", ".join(str(M) for M in group)
            col = colors[order] if order in group else colors[N]
            plot_branch(mu_fine[ok], curves[N][ok], np.ones(ok.sum(), bool), ax=ax2,
                        color=col, label=f"IMSHB order {names}",
                        lw=2.0 if order in group else 0.9)
        ax2.plot(mu_tab, amps, "o", color="k", ms=3, mfc="white", label="shooting")
        ax2.plot([mv], [amp], "o", color=colors[order], ms=7)
        ax2.axvline(mv, color="0.7", lw=0.8)
        ax2.set_xlabel("μ")
        ax2.set_ylabel("first-harmonic amplitude a")
        ax2.legend(loc="upper left", fontsize="x-small")
        ax2.set_title("bifurcation diagram (stable solid, unstable dashed)", fontsize="medium")
        for ax in axes:
            ax.xaxis.set_major_locator(MaxNLocator(5))
            ax.yaxis.set_major_locator(MaxNLocator(5))

    controls = {"mu": slider("μ", round(0.5 * mu_max, 3), float(mu_tab[0]), mu_max,
                             mu_max / 200),
                "order": w.ToggleButtons(options=[("order 2", 2), ("order 3", 3),
                                                  ("order 4", 4)], value=2,
                                         description="IMSHB")}
    return Explorer(draw, controls, ncols=2, figsize=(10.0, 4.2))


# ---- new explorers go above this line (anchor for concurrent appends; keep it last) ----
from .m4_explorers import trace_determinant_explorer  # noqa: E402
from .m4_bifurcation_explorers import bifurcation_explorer, draw_duffing_folds, draw_normal_form, duffing_fold_explorer  # noqa: E402,E501
