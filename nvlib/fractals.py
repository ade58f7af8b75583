r"""Dimensions of fractal sets: basin boundaries by the uncertainty exponent and box counting.

* :func:`uncertainty_exponent` -- McDonald, Grebogi, Ott & Yorke (1985): an initial state x
  is ε-uncertain when x - ε e and x + ε e (e a unit vector along one state) do not both go
  to the attractor x goes to.  The fraction of uncertain states in a region scales as

  .. math:: f(\varepsilon) \sim \varepsilon^{\alpha}, \qquad D = N - \alpha ,

  N the dimension of the region and D the (box-counting) dimension of the basin boundary:
  α = 1 (D = N - 1) for a smooth boundary, α < 1 for a fractal one -- a small α means
  that improving the accuracy of the initial state by a factor 10 barely reduces the
  fraction of outcomes one cannot predict.
* :func:`box_counting_dimension` -- the number N(s) of boxes of side s that meet a set,
  N(s) ~ s^(-D), on a boolean grid (e.g. the boundary cells of a basin picture,
  :func:`boundary_cells`).

References: S. W. McDonald, C. Grebogi, E. Ott and J. A. Yorke, Fractal basin boundaries,
*Physica D* **17**, 125-153, 1985; F. C. Moon, *Chaotic and Fractal Dynamics*, Wiley, 1992,
ch. 6-7.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validation import (check_array, check_attractor_options, check_int, check_real,
                          check_steps_per_period, check_work)
from .results import Result

__all__ = ["uncertainty_exponent", "UncertaintyExponent", "box_counting_dimension",
           "BoxCounting", "boundary_cells"]


def _fit_slope(logx, logy, weights=None):
    """(Weighted) least-squares slope, intercept and the slope's standard error."""
    w = np.ones_like(logx) if weights is None else np.asarray(weights, dtype=float)
    sw = np.sqrt(w)
    A = np.vstack([logx, np.ones_like(logx)]).T
    coef, *_ = np.linalg.lstsq(A * sw[:, None], logy * sw, rcond=None)
    n = logx.size
    if n > 2:
        r = (logy - A @ coef) * sw
        s2 = float(r @ r) / (n - 2)
        xm = np.sum(w * logx) / np.sum(w)
        se = float(np.sqrt(s2 / np.sum(w * (logx - xm) ** 2)))
    else:
        se = float("nan")
    return float(coef[0]), float(coef[1]), se


# ---------------------------------------------------------------------------------------
# Uncertainty exponent
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class UncertaintyExponent(Result):
    """Result of :func:`uncertainty_exponent`.

    Attributes
    ----------
    eps : ndarray, shape (k,)
        Perturbations ε (units of the perturbed state).
    fraction : ndarray, shape (k,)
        Fraction f(ε) of ε-uncertain states among the resolved samples.
    counts : ndarray of int, shape (k,)
        Number of uncertain samples at each ε.
    n_resolved : ndarray of int, shape (k,)
        Samples whose three members all reached an attractor (labels >= 0).
    alpha : float
        Uncertainty exponent, slope of log f against log ε.
    alpha_error : float
        Standard error of the slope (from the scatter about the fitted line).
    dimension : float
        Box-counting dimension of the basin boundary, ``n_dims - alpha``.
    n_dims : int
        Dimension of the sampled region.
    """

    eps: np.ndarray
    fraction: np.ndarray
    counts: np.ndarray
    n_resolved: np.ndarray
    alpha: float
    alpha_error: float
    dimension: float
    n_dims: int
    success: bool = True
    status: str = "fitted"
    message: str = ""

    def __repr__(self):
        return (f"UncertaintyExponent(alpha={self.alpha:.3f} ± {self.alpha_error:.3f}, "
                f"boundary dimension {self.dimension:.3f})")

    def plot(self, ax=None, **kwargs):
        """log-log plot of f(ε) with the fitted power law; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        kwargs.setdefault("marker", "o")
        kwargs.setdefault("linestyle", "none")
        lines = ax.loglog(self.eps, self.fraction, **kwargs)
        ok = self.fraction > 0
        c = np.polyfit(np.log(self.eps[ok]), np.log(self.fraction[ok]), 1)
        lines += ax.loglog(self.eps, np.exp(np.polyval(c, np.log(self.eps))), "k--", lw=0.8,
                           label=f"α = {self.alpha:.3f}, D = {self.dimension:.3f}")
        ax.set_xlabel("ε")
        ax.set_ylabel("fraction uncertain f(ε)")
        return lines


def _forced_classifier(system, n_transient, n_record, max_period, tol, merge_tol,
                       steps_per_period, attractors):
    from .attractors import classify_attractors
    from .maps import StroboscopicMap
    smap = StroboscopicMap(system, steps_per_period)

    def classify(X):
        return classify_attractors(smap, X, n_transient=n_transient, n_record=n_record,
                                   max_period=max_period, tol=tol, merge_tol=merge_tol,
                                   attractors=attractors).labels
    return classify


def uncertainty_exponent(system, xlim, ylim, eps=None, *, n_samples=2000, direction=0,
                         seed=0, base_state=None, dims=(0, 1), n_transient=100, n_record=16,
                         max_period=4, tol=1e-6, merge_tol=1e-4, steps_per_period=100,
                         attractors=None, min_count=5):
    r"""Uncertainty exponent α and boundary dimension D = 2 - α of the basins in a box.

    ``n_samples`` states x are drawn uniformly in ``xlim`` × ``ylim`` (fixed ``seed``); each
    is classified together with x ± ε e_direction for every ε.  The state is ε-uncertain
    when the three labels are not all equal; f(ε) is the uncertain share of the samples
    whose three members were all resolved, and α the slope of log f against log ε, fitted
    by least squares weighted by the counts (var log f ≈ 1/count) over the ε with at least
    ``min_count`` uncertain states.

    Parameters
    ----------
    system : System or callable
        A periodically forced system, classified by the attractor its stroboscopic map
        reaches (:func:`~nvlib.classify_attractors` with the options below); or any callable
        ``labels = system(X)`` for states X of shape (n_states, N) returning integer labels
        (negative = unresolved).
    xlim, ylim : (float, float)
        The sampled box of the two states ``dims``.
    eps : array_like, optional
        Perturbations (> 0); default 9 values from 1e-5 to 1e-1 times the box width along
        ``direction``, logarithmically spaced.
    n_samples : int
        Number of random states (>= 10).
    direction : int or str
        Which of the two sampled states is perturbed: 0 the first of ``dims``, 1 the second.
    seed : int
        Seed of the random states (results are deterministic).
    base_state : array_like, optional
        Values of the other states (systems with more than two states).
    dims : (int, int)
        Indices of the two sampled states.
    min_count : int
        Fewest uncertain states for an ε to enter the fit.
    n_transient, n_record, max_period, tol, merge_tol, steps_per_period, attractors
        Options of the classification (as :func:`~nvlib.basin_of_forced`); pass the
        ``attractors`` of a basin computed before so the labels agree with it.

    Returns
    -------
    UncertaintyExponent

    Examples
    --------
    A straight boundary x = 0.3 has α = 1 (D = 1):

    >>> res = uncertainty_exponent(lambda X: (X[0] > 0.3).astype(int), (0, 1), (0, 1),
    ...                            n_samples=20000)
    >>> round(res.alpha, 2), round(res.dimension, 2)
    (1.0, 1.0)
    """
    from .systems import System
    (x0, x1), (y0, y1) = (check_array("xlim", xlim, shape=(2,)), check_array("ylim", ylim, shape=(2,)))
    if not (x1 > x0 and y1 > y0):
        raise ValueError(f"`xlim` and `ylim` must be increasing ranges (a, b) with b > a, got "
                         f"{tuple(np.ravel(xlim))} and {tuple(np.ravel(ylim))}.")
    n_samples = check_int("n_samples", n_samples, 10, 1_000_000)
    seed = check_int("seed", seed, 0)
    if direction not in (0, 1):
        raise ValueError(f"`direction` must be 0 (perturb the first state of `dims`) or 1, "
                         f"got {direction!r}.")
    width = (x1 - x0) if direction == 0 else (y1 - y0)
    min_count = check_int("min_count", min_count, 1, n_samples)
    eps = (width * np.logspace(-5, -1, 9) if eps is None
           else check_array("eps", eps, ndim=1, min_size=2))
    if np.any(eps <= 0):
        raise ValueError(f"`eps` must hold positive perturbations, got {eps!r}.")
    eps = np.sort(eps)
    # the options of the forced classifier are checked even for a callable classifier
    n_transient, n_record, max_period, tol, merge_tol = check_attractor_options(
        n_transient, n_record, max_period, tol, merge_tol)
    steps_per_period = check_steps_per_period(steps_per_period)
    if isinstance(system, System):
        check_work(n_samples * (2 * eps.size + 1) * (n_transient + n_record) * steps_per_period,
                   ("n_samples", "eps", "n_transient", "n_record", "steps_per_period"))
        n = system.n_states
        dims = tuple(system.state_index(d) for d in dims)
        if len(dims) != 2 or dims[0] == dims[1]:
            raise ValueError(f"`dims` must name two different states, got {dims}.")
        base = (np.zeros(n) if base_state is None else system.check_state(base_state, "base_state"))
        classify = _forced_classifier(system, n_transient, n_record, max_period, tol, merge_tol,
                                      steps_per_period, attractors)
    elif callable(system):
        n, base, classify = 2, np.zeros(2), system
        dims = (0, 1)
    else:
        raise ValueError(f"`system` must be an nvlib System or a callable labels(X), got "
                         f"{type(system).__name__}.")
    rng = np.random.default_rng(seed)
    pts = np.repeat(base[:, None], n_samples, axis=1)
    pts[dims[0]] = rng.uniform(x0, x1, n_samples)
    pts[dims[1]] = rng.uniform(y0, y1, n_samples)
    k = eps.size
    X = np.repeat(pts[:, None, :], 2 * k + 1, axis=1)         # (n, 2k + 1, N)
    e = dims[direction]
    X[e, 1:k + 1] -= eps[:, None]
    X[e, k + 1:] += eps[:, None]
    labels = np.asarray(classify(X.reshape(n, -1)), dtype=int).reshape(2 * k + 1, n_samples)
    ref, minus, plus = labels[0], labels[1:k + 1], labels[k + 1:]
    resolved = (ref >= 0) & (minus >= 0) & (plus >= 0)
    uncertain = resolved & ((minus != ref) | (plus != ref))
    n_res = resolved.sum(axis=1)
    counts = uncertain.sum(axis=1)
    frac = np.where(n_res > 0, counts / np.maximum(n_res, 1), np.nan)
    ok = np.isfinite(frac) & (counts >= min_count)
    if ok.sum() < 2:
        return UncertaintyExponent(eps=eps, fraction=frac, counts=counts, n_resolved=n_res,
                                   alpha=float("nan"), alpha_error=float("nan"),
                                   dimension=float("nan"), n_dims=2, success=False,
                                   status="too few uncertain states",
                                   message=f"fewer than two ε have {min_count} uncertain "
                                           "states or more: no boundary in the box, too few "
                                           "samples or too small ε.")
    # var(log f) ~ 1 / count (Poisson): weight each epsilon by its count
    alpha, _, se = _fit_slope(np.log(eps[ok]), np.log(frac[ok]), counts[ok])
    return UncertaintyExponent(eps=eps, fraction=frac, counts=counts, n_resolved=n_res,
                               alpha=alpha, alpha_error=se, dimension=2 - alpha, n_dims=2,
                               message=f"{int(counts.sum())} uncertain pairs over {k} values "
                                       f"of ε; {int(n_samples - n_res.min())} samples "
                                       "unresolved at worst.")


# ---------------------------------------------------------------------------------------
# Box counting
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class BoxCounting(Result):
    """Result of :func:`box_counting_dimension`.

    Attributes
    ----------
    sizes : ndarray, shape (k,)
        Box sides in grid cells.
    counts : ndarray of int, shape (k,)
        Boxes that contain at least one cell of the set.
    dimension : float
        Slope of log N(s) against log(1/s) over the fitted sizes.
    dimension_error : float
        Standard error of the slope.
    """

    sizes: np.ndarray
    counts: np.ndarray
    dimension: float
    dimension_error: float
    success: bool = True
    status: str = "fitted"
    message: str = ""

    def __repr__(self):
        return f"BoxCounting(dimension {self.dimension:.3f} ± {self.dimension_error:.3f})"

    def plot(self, ax=None, **kwargs):
        """log-log plot of N(s) against 1/s; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        kwargs.setdefault("marker", "s")
        lines = ax.loglog(1.0 / self.sizes, self.counts, **kwargs)
        ax.set_xlabel("1 / box size (cells⁻¹)")
        ax.set_ylabel("boxes N(s)")
        return lines


def boundary_cells(labels):
    """Boolean grid of the cells whose right or upper neighbour has another label.

    The basin boundary as a set of cells, one cell thick.

    Parameters
    ----------
    labels : array_like of int, shape (ny, nx)
        A basin picture, e.g. ``basin.labels``.
    """
    lab = check_array("labels", labels, ndim=2, dtype=int)
    b = np.zeros(lab.shape, dtype=bool)
    dx = lab[:, 1:] != lab[:, :-1]
    dy = lab[1:, :] != lab[:-1, :]
    b[:, :-1] |= dx            # one cell per edge between labels: the boundary is one
    b[:-1, :] |= dy            # cell thick, so that a smooth boundary counts as D = 1
    return b


def box_counting_dimension(mask, sizes=None):
    r"""Box-counting dimension of the set of True cells of a 2-D boolean grid.

    N(s), the number of s × s boxes (s in cells) containing a True cell, is counted for
    box sides s = 1, 2, 4, ... up to an eighth of the shorter side (or ``sizes``), and

    .. math:: D = -\frac{d \log N(s)}{d \log s}

    is the least-squares slope.  A grid resolves a fractal only between its cell size and
    its extent: on a picture of a smooth curve D → 1, of a filled region D → 2.

    Parameters
    ----------
    mask : array_like of bool, shape (ny, nx)
        The set (e.g. :func:`boundary_cells` of a basin's labels).
    sizes : array_like of int, optional
        Box sides in cells (>= 1, at least two).

    Returns
    -------
    BoxCounting

    Examples
    --------
    >>> m = np.zeros((256, 256), bool); m[100, :] = True            # a straight line
    >>> round(box_counting_dimension(m).dimension, 3)
    1.0
    """
    m = check_array("mask", mask, ndim=2, dtype=bool)
    ny, nx = m.shape
    if sizes is None:
        top = max(1, min(nx, ny) // 8)
        sizes = 2 ** np.arange(int(np.log2(top)) + 1)
    sizes = check_array("sizes", sizes, ndim=1, min_size=2, dtype=float)
    if np.any(sizes < 1) or np.any(sizes != np.round(sizes)) or np.any(sizes > min(nx, ny)):
        raise ValueError(f"`sizes` must be whole numbers of cells in [1, {min(nx, ny)}], got "
                         f"{sizes!r}.")
    sizes = np.unique(sizes.astype(int))
    if sizes.size < 2:
        raise ValueError("`sizes` must hold at least two different box sides.")
    if not m.any():
        return BoxCounting(sizes=sizes, counts=np.zeros(sizes.size, int), dimension=float("nan"),
                           dimension_error=float("nan"), success=False, status="empty set",
                           message="the mask has no True cell")
    counts = []
    for s in sizes:
        py, px = -ny % s, -nx % s
        mm = np.pad(m, ((0, py), (0, px)))
        blocks = mm.reshape(mm.shape[0] // s, s, mm.shape[1] // s, s).any(axis=(1, 3))
        counts.append(int(blocks.sum()))
    counts = np.array(counts)
    D, _, se = _fit_slope(-np.log(sizes.astype(float)), np.log(counts.astype(float)))
    return BoxCounting(sizes=sizes, counts=counts, dimension=D, dimension_error=se,
                       message=f"box sides {sizes.min()}-{sizes.max()} cells")
