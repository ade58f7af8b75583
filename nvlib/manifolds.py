r"""Stable and unstable manifolds of a saddle fixed point of a planar map.

For a periodically forced oscillator the saddle is a periodic orbit seen on the
stroboscopic section, and its manifolds organise the phase plane: the stable manifold
:math:`W^s` is the boundary between the basins of the coexisting attractors (lecture 35),
and a transverse crossing of :math:`W^s` and :math:`W^u` is a homoclinic tangle, the
geometric source of chaos and of fractal basin boundaries (lecture 41, where the crossing
is compared with Melnikov's prediction).

The method is the classical one of growing a manifold from a fundamental domain (Parker &
Chua 1989, ch. 6; Krauskopf et al. 2005 review it): near the saddle :math:`x^*` the
unstable manifold is tangent to the unstable eigenvector :math:`v_u` of the map's
Jacobian; the segment :math:`x^* + s\,v_u`, :math:`s \in [h, h\lambda_u]`, is mapped
once onto (nearly) its own continuation, so its images :math:`P^k` of it, joined, are the
manifold.  Where the images stretch, points are inserted in the fundamental domain and
mapped afresh, keeping consecutive points closer than ``max_gap``.  The stable manifold is
the unstable manifold of the inverse map :math:`P^{-1}`, one period backward in time
(:func:`nvlib.integrate_ensemble` with ``tf < t0``).  With a negative multiplier the
branches alternate sides, and the second iterate is used.

No well-kept Python library grows manifolds of the Poincare map of a forced flow (the
continuation packages do equilibria and orbits); this is written by hand for that reason.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._validation import MAX_SAMPLES, check_array, check_int, check_real
from .results import Result

__all__ = ["SaddleManifolds", "saddle_manifolds"]


@dataclass(frozen=True, repr=False)
class SaddleManifolds(Result):
    """Stable and unstable manifolds of a saddle of a planar map.

    Attributes
    ----------
    saddle : ndarray, shape (2,)
        The saddle fixed point.
    multipliers : ndarray, shape (2,)
        Its multipliers, (stable, unstable): ``abs(multipliers[0]) < 1 < abs(multipliers[1])``.
    directions : ndarray, shape (2, 2)
        The stable and unstable eigenvectors as columns (unit length).
    stable, unstable : tuple of ndarray
        The two branches of each manifold (the two sides of the saddle), each of shape
        (2, n) in arc order from the saddle; NaN columns break a branch where it leaves
        ``bounds`` or a point escaped.
    status : str
        "completed", or "truncated" when a branch reached ``max_points`` before ``n_iter``
        images.
    """

    saddle: np.ndarray
    multipliers: np.ndarray
    directions: np.ndarray
    stable: tuple
    unstable: tuple
    bounds: tuple | None = None
    status: str = "completed"
    message: str = ""
    success: bool = True
    n_images: dict = field(default_factory=dict)

    def __repr__(self):
        n_s = sum(b.shape[1] for b in self.stable)
        n_u = sum(b.shape[1] for b in self.unstable)
        return (f"SaddleManifolds(saddle={np.round(self.saddle, 6).tolist()}, "
                f"multipliers={np.round(self.multipliers, 4).tolist()}, stable={n_s} points, "
                f"unstable={n_u} points, status={self.status!r})")

    def _points(self, which):
        branches = getattr(self, which)
        pts = np.concatenate([b for b in branches], axis=1) if branches else np.zeros((2, 0))
        return pts[:, np.all(np.isfinite(pts), axis=0)]

    def min_distance(self, exclude=None):
        """Smallest distance between a point of W^u and a point of W^s, both farther than
        ``exclude`` from the saddle (default 5 % of the bounding box or of the extent).

        Near a homoclinic tangency this tends to zero (to the sampling ``max_gap``)."""
        from scipy.spatial import cKDTree
        exclude = self._exclusion(exclude)
        s, u = self._points("stable"), self._points("unstable")
        s = s[:, np.hypot(*(s - self.saddle[:, None])) > exclude]
        u = u[:, np.hypot(*(u - self.saddle[:, None])) > exclude]
        if not s.shape[1] or not u.shape[1]:
            return np.inf
        d, _ = cKDTree(s.T).query(u.T)
        return float(d.min())

    def crossings(self, exclude=None):
        """Number of crossings of W^u with W^s away from the saddle (farther than
        ``exclude``); > 0 means transverse homoclinic points: a homoclinic tangle."""
        exclude = self._exclusion(exclude)
        segs = []
        for which in ("stable", "unstable"):
            a, b = [], []
            for br in getattr(self, which):
                p, q = br[:, :-1], br[:, 1:]
                ok = (np.all(np.isfinite(p), 0) & np.all(np.isfinite(q), 0)
                      & (np.hypot(*(p - self.saddle[:, None])) > exclude)
                      & (np.hypot(*(q - self.saddle[:, None])) > exclude))
                a.append(p[:, ok])
                b.append(q[:, ok])
            segs.append((np.concatenate(a, 1), np.concatenate(b, 1)))
        (p1, q1), (p2, q2) = segs
        if not p1.shape[1] or not p2.shape[1]:
            return 0
        # candidate pairs from a k-d tree of segment midpoints (two segments can only cross
        # if their midpoints are closer than half their lengths summed), then the exact test
        from scipy.spatial import cKDTree
        m1, m2 = 0.5 * (p1 + q1), 0.5 * (p2 + q2)
        l1, l2 = np.hypot(*(q1 - p1)), np.hypot(*(q2 - p2))
        near = cKDTree(m2.T).query_ball_point(m1.T, r=0.5 * (l1 + l2.max()) + 1e-12)
        i = np.repeat(np.arange(len(near)), [len(n) for n in near])
        if not i.size:
            return 0
        j = np.concatenate([np.asarray(n, dtype=int) for n in near])
        r, d = q1[:, i] - p1[:, i], q2[:, j] - p2[:, j]
        w = p2[:, j] - p1[:, i]
        den = r[0] * d[1] - r[1] * d[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (w[0] * d[1] - w[1] * d[0]) / den
            v = (w[0] * r[1] - w[1] * r[0]) / den
        count = int(np.count_nonzero((den != 0) & (t >= 0) & (t < 1) & (v >= 0) & (v < 1)))
        return count

    def _exclusion(self, exclude):
        if exclude is not None:
            return check_real("exclude", exclude, 0)
        if self.bounds is not None:
            (x0, x1), (y0, y1) = self.bounds
            return 0.05 * float(np.hypot(x1 - x0, y1 - y0))
        pts = np.concatenate([self._points("stable"), self._points("unstable")], axis=1)
        return 0.05 * float(np.hypot(*np.ptp(pts, axis=1))) if pts.size else 0.0

    def plot(self, ax=None, *, which=("stable", "unstable"), colors=("C0", "C3"), **kwargs):
        """Draw the manifolds (stable blue, unstable red by default) and the saddle."""
        import matplotlib.pyplot as plt
        ax = ax or plt.figure().gca()
        kwargs.setdefault("lw", 1.0)
        artists = []
        for name, color in zip(("stable", "unstable"), colors):
            if name not in which:
                continue
            for k, br in enumerate(getattr(self, name)):
                artists += ax.plot(br[0], br[1], color=color,
                                   label=f"$W^{name[0]}$" if k == 0 else None, **kwargs)
        artists += ax.plot(*self.saddle, "x", color="k", ms=7, label="saddle")
        return artists


def saddle_manifolds(system, x0, *, which="both", h=1e-4, n_iter=40, max_gap=None, bounds=None,
                     max_points=20000, n_domain=40):
    r"""Grow the stable and unstable manifolds of the saddle of a planar map near ``x0``.

    Parameters
    ----------
    system : nvlib.StroboscopicMap or 2-state map
        The map P (for the stable manifold a :class:`~nvlib.maps.StroboscopicMap`, whose
        inverse is one period backward in time).
    x0 : array_like, shape (2,)
        A guess of the saddle (refined by :func:`nvlib.find_fixed_point`).
    which : {"both", "stable", "unstable"}
    h : float
        Length of the first step off the saddle along each eigenvector, in state units
        (the linear approximation's error there is O(h^2)).
    n_iter : int
        Most images of the fundamental domain joined (>= 1); each multiplies the branch
        length by about the unstable multiplier.  A branch stops earlier when a whole image
        has left ``bounds`` or at ``max_points``.
    max_gap : float, optional
        Largest distance between consecutive points (default: 1/400 of the diagonal of
        ``bounds``, else of the first image's extent x 0.01).
    bounds : ((xmin, xmax), (ymin, ymax)), optional
        Region drawn: points outside it are not refined (and are NaN in the branches).
    max_points : int
        Cap on the points of one branch; reaching it ends that branch (status "truncated").
    n_domain : int
        Points of the initial fundamental domain (>= 4).

    Returns
    -------
    SaddleManifolds

    Raises
    ------
    ValueError
        ``x0`` that does not lead to a fixed point, or to one that is not a saddle (naming
        its multipliers); a map that is not planar; a stable manifold asked of a map with
        no inverse; bad sizes.

    Examples
    --------
    The two-well Duffing x'' + 0.25 x' - x + x^3 = 0.3 cos t: the saddle orbit near the
    origin and its manifolds, which cross (a homoclinic tangle) at this forcing:

    >>> import nvlib as nv
    >>> P = nv.StroboscopicMap(nv.Duffing(delta=0.25, alpha=-1, beta=1, gamma=0.3, omega=1))
    >>> W = nv.saddle_manifolds(P, [0, 0], bounds=((-2, 2), (-1.5, 1.5)))  # doctest: +SKIP
    >>> W.crossings() > 0                                                  # doctest: +SKIP
    True
    """
    from .equilibria import find_fixed_point
    from .maps import StroboscopicMap
    P = system
    if getattr(P, "n_states", None) != 2 or not getattr(P, "is_map", False):
        raise ValueError("`system` must be a map of two states (e.g. nv.StroboscopicMap of a "
                         "1-DOF forced oscillator).")
    if which not in ("both", "stable", "unstable"):
        raise ValueError(f"`which` must be 'both', 'stable' or 'unstable', got {which!r}.")
    if which != "unstable" and not isinstance(P, StroboscopicMap):
        raise ValueError("The stable manifold needs the inverse map: pass a "
                         "nv.StroboscopicMap (inverse = one period backward), or which='unstable'.")
    x0 = check_array("x0", x0, shape=(2,))
    h = check_real("h", h, 0, low_open=True)
    n_iter = check_int("n_iter", n_iter, 1, 200)
    max_points = check_int("max_points", max_points, 10, MAX_SAMPLES)
    n_domain = check_int("n_domain", n_domain, 4, max_points)
    if bounds is not None:
        b = check_array("bounds", bounds, shape=(2, 2))
        if not (b[0, 0] < b[0, 1] and b[1, 0] < b[1, 1]):
            raise ValueError(f"`bounds` must be ((xmin, xmax), (ymin, ymax)) with min < max, got {bounds!r}.")
        bounds = ((float(b[0, 0]), float(b[0, 1])), (float(b[1, 0]), float(b[1, 1])))
    fp = find_fixed_point(P, x0)
    if not fp.success:
        raise ValueError(f"No fixed point of the map found from `x0` = {x0.tolist()}: {fp.message}")
    mu, vec = fp.eigenvalues, fp.eigenvectors
    if np.any(np.abs(mu.imag) > 1e-9) or not (np.min(np.abs(mu)) < 1 < np.max(np.abs(mu))):
        raise ValueError(f"The fixed point {np.round(fp.x, 6).tolist()} reached from `x0` is not "
                         f"a saddle: multipliers {np.round(mu, 6).tolist()} (one inside and one "
                         "outside the unit circle, both real, are needed).")
    order = np.argsort(np.abs(mu))
    mu, vec = mu.real[order], vec.real[:, order]
    vec = vec / np.linalg.norm(vec, axis=0)
    if max_gap is None:
        if bounds is not None:
            max_gap = np.hypot(bounds[0][1] - bounds[0][0], bounds[1][1] - bounds[1][0]) / 400
        else:
            max_gap = 0.01
    max_gap = check_real("max_gap", max_gap, 0, low_open=True)

    def forward(X, n):
        return _iterate(P, X, n, backward=False)

    def backward(X, n):
        return _iterate(P, X, n, backward=True)

    out, images, status, msgs = {"stable": (), "unstable": ()}, {}, "completed", []
    for name, k, step in (("stable", 0, backward), ("unstable", 1, forward)):
        if which not in ("both", name):
            continue
        lam = mu[k] if name == "unstable" else 1.0 / mu[k]
        n_per = 1 if lam > 0 else 2                   # flip saddle: the second iterate
        lam = abs(lam) ** n_per
        branches = []
        for side in (1.0, -1.0):
            br, n_img, full = _grow_branch(fp.x, side * vec[:, k], lam, h,
                                           lambda X, n: step(X, n * n_per), n_iter, max_gap,
                                           bounds, max_points, n_domain)
            branches.append(br)
            images[f"{name}{'+' if side > 0 else '-'}"] = n_img
            if full:
                status = "truncated"
                msgs.append(f"{name} branch {'+' if side > 0 else '-'} stopped at "
                            f"max_points = {max_points} after {n_img} images")
        out[name] = tuple(branches)
    return SaddleManifolds(saddle=fp.x.copy(), multipliers=mu, directions=vec,
                           stable=out["stable"], unstable=out["unstable"], bounds=bounds,
                           status=status, message="; ".join(msgs), success=True,
                           n_images=images)


def _iterate(P, X, n, backward):
    """n iterates of the stroboscopic map (or its inverse) for states X (2, N)."""
    if not isinstance(X, np.ndarray) or X.shape[1] == 0:
        return X
    if not backward and not hasattr(P, "flow"):
        for _ in range(n):
            X = P(X)
        return X
    from .ensemble import integrate_ensemble
    T = P.map_period
    span = (P.t0, P.t0 - n * T) if backward else (P.t0, P.t0 + n * T)
    res = integrate_ensemble(P.flow, X, span, T / P.steps_per_period,
                             max_amplitude=P.max_amplitude)
    return res.final_state


def _grow_branch(x_star, v, lam, h, step, n_iter, max_gap, bounds, max_points, n_domain):
    """One branch: images 0..n_iter of the fundamental domain s in [h, h lam], refined.

    Returns (points (2, n) in arc order with NaN breaks, images computed, truncated?)."""
    def seed(u):
        return x_star[:, None] + v[:, None] * (h * lam ** u)[None, :]

    def inside(X):
        ok = np.all(np.isfinite(X), axis=0)
        if bounds is not None:
            (x0, x1), (y0, y1) = bounds
            ok &= (X[0] >= x0) & (X[0] <= x1) & (X[1] >= y0) & (X[1] <= y1)
        return ok

    u = np.linspace(0.0, 1.0, n_domain)
    X = seed(u)
    pieces, total, truncated, k_done = [x_star[:, None]], 1, False, 0
    for k in range(n_iter + 1):
        if k:
            X = step(X, 1)
        for _ in range(30):                           # refine this image
            ok = inside(X)
            gap = np.hypot(*np.diff(X, axis=1))
            bad = (~np.isfinite(gap) | (gap > max_gap)) & (ok[:-1] | ok[1:])
            bad &= np.diff(u) > 1e-12
            # as many points per wide gap as it is wide (one pass instead of many halvings)
            m = np.where(bad, np.minimum(np.nan_to_num(gap / max_gap, nan=8.0, posinf=8.0), 64),
                         0).astype(int)
            m[bad] = np.maximum(m[bad], 1)
            if not bad.any() or total + X.shape[1] + m.sum() > max_points:
                break
            idx = np.repeat(np.arange(m.size), m)
            frac = np.concatenate([np.arange(1, k_ + 1) / (k_ + 1) for k_ in m[m > 0]])
            um = u[idx] + frac * (u[idx + 1] - u[idx])
            Xm = step(seed(um), k) if k else seed(um)
            u_all = np.concatenate([u, um])
            order = np.argsort(u_all, kind="stable")
            u, X = u_all[order], np.concatenate([X, Xm], axis=1)[:, order]
        if k and total + X.shape[1] > max_points:   # this image would overrun the cap
            truncated = True
            break
        Y = X.copy()
        Y[:, ~inside(X)] = np.nan
        Y = Y[:, :-1] if k < n_iter else Y
        gap = np.hypot(*np.diff(Y, axis=1))
        wide = np.flatnonzero(gap > 4 * max_gap)      # left unrefined (cap): break the line
        if wide.size:
            Y = np.insert(Y, wide + 1, np.nan, axis=1)
        pieces.append(Y)
        total += Y.shape[1]
        k_done = k
        if not inside(X).any():                       # the whole image left the region
            break
    return np.concatenate(pieces, axis=1), k_done, truncated
