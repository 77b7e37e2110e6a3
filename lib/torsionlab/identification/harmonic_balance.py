"""Harmonic-balance estimator of the coupling's Duffing parameters (better than Eq. 19).

One-term harmonic balance of ``ẍ + 2μẋ + ω₀²x + αx³ = F cos Ωt`` with
``x = a cos(Ωt − γ)`` (``cos³ = ¾cos + ¼cos3``, the 3Ω term dropped) gives the
amplitude equation

    a² [(ω₀² + ¾αa² − Ω²)² + (2μΩ)²] = F² ,

exact for a linear coupling (α = 0: the closed-form receptance magnitude) and
reducing to the paper's Eq. 19 when ``ω₀² − Ω² → −2ω₀σ``, ``2μΩ → 2μω₀``.
In ``s = a²/a_ref²`` with ``β = ¾α a_ref²/ω₀²``, ``d = 1 − Ω²/ω₀²``, ``g = 2μΩ/ω₀²``,
``f² = F²/(ω₀⁴ a_ref²)`` it is the cubic ``β²s³ + 2βd s² + (d² + g²)s − f² = 0``;
up to three positive roots exist inside the jump region. The fit residual of a
point is ``ln a_model − ln a_i`` where ``a_model`` is the root nearest the
measured amplitude (branch following, so up-, down- and mixed sweeps through a
jump are all valid), i.e. a relative amplitude error: sensor noise proportional
to the amplitude gets equal weight everywhere, unlike the a⁶ weighting of Eq. 21.

Fitting: ``scipy.optimize.least_squares`` (trust-region reflective, bounds
μ > 0), a robust ``soft_l1`` pass with ``f_scale = 0.05`` (5 % amplitude error) from
every start (``START_NFEV`` evaluations each, the best continues), then from the best a
``soft_l1`` pass with ``f_scale = 2·σ̂`` (σ̂ the MAD scale of the first pass's residuals).
With few points (n − 4 < ``SMALL_DOF`` = 20, where the MAD scale is too noisy to set the
loss) and no residual beyond ``OUTLIER_SIGMAS`` = 4 robust standard deviations (MAD scale
× √(n/(n − 4))) the final estimate is plain least squares; otherwise the robust one. With ``loss="linear"`` every
pass is plain least squares. Multi-start from the paper's estimate and peak/half-power
estimates with β = 0, ±0.05, ±0.2.

Jumps (``branch="follow"``, points in a jump region at the estimate): the followed residual
is discontinuous wherever the model's fold crosses a point, so the search is repeated over
the fold's position — first in tip coordinates (:func:`tip_to_p`) from the estimate and from
a tip placed at every candidate drop (:func:`fold_candidates`), then in exact fold
coordinates (:func:`fold_to_p`) inside every candidate jump cell ``Ω_f ∈ (Ω_k, Ω_{k+1})``
(box bounds: a best fold at a data point is an active bound), lowest cost kept; the final
passes and the profile's inner fits also run in the estimate's cell (``fit_quality``:
``fold_starts``, ``fold_hz``, ``fold_between_points_hz``, ``fold_at_data_point``).

Uncertainty: ``s²(JᵀJ)⁻¹`` (s² = Σr²/(n − 4); for a robust final estimate Huber's
sandwich scale Σψ²/(n − 4)/mean(ψ')²) mapped to physical parameters by the delta method,
95 % intervals with Student's t — unless the stated rule of :mod:`.profile` (few points,
light damping, a bound, near-singular Jacobian, curvature) asks for the profile-likelihood
intervals, which then replace them for ω₀, μ, ζ, α (and f₀, k, c that follow from them).
"""
from __future__ import annotations

import math

import numpy as np
from scipy import stats
from scipy.optimize import least_squares

from ..errors import FitError
from .result import IdentificationResult, Parameter

OUTLIER_SIGMAS = 4.0  # few points: robust → plain least squares when no residual exceeds this
SMALL_DOF = 20  # "few points": n − 4 below this
ASYMPTOTIC_DOF = 1000  # from this many degrees of freedom the Wald intervals are kept
START_NFEV = 80  # evaluations per start (the best start then continues)
MAX_START_POINTS = 1500  # multi-start on at most this many points (then polished on all)
FOLD_NFEV = 40  # evaluations per fold-position start (branch following, jump region)
FOLD_MIN_FRACTION = 0.5  # a drop after a point with at least this fraction of max(a)

__all__ = ["hb_amplitude_branches", "hb_amplitude_nearest", "hb_fit", "peak_seed",
           "check_resonance_inside"]


def _cubic_roots(beta, d, g, f2):
    """Positive real roots s of β²s³ + 2βd s² + (d²+g²)s − f² = 0, shape (n, 3), NaN-padded.

    Closed form, vectorised over the points (trigonometric form for three real roots,
    Cardano's for one), then Newton-polished on the original cubic; a point whose
    polished residual is still not small falls back to the companion-matrix eigenvalues
    (only those points). Cost O(n) numpy operations, no per-point linear algebra.
    """
    d = np.asarray(d, float)
    g = np.asarray(g, float)
    n = len(d)
    out = np.full((n, 3), np.nan)
    c1 = d * d + g * g
    if abs(beta) < 1e-13:  # one root near the linear one; Newton keeps its β-dependence
        s = f2 / c1
        for _ in range(3):
            G = ((beta ** 2 * s + 2 * beta * d) * s + c1) * s - f2
            dG = (3 * beta ** 2 * s + 4 * beta * d) * s + c1
            s = s - G / dG
        out[:, 0] = s
        return out
    p2 = 2 * d / beta
    p1 = c1 / beta ** 2
    p0 = np.full(n, -f2 / beta ** 2)
    # depressed cubic y³ + p y + q = 0, s = y − p2/3
    sh = p2 / 3.0
    p = p1 - p2 * sh
    q = 2 * sh ** 3 - sh * p1 + p0
    disc = (q / 2) ** 2 + (p / 3) ** 3
    r = np.full((n, 3), np.nan)
    three = disc < 0  # three distinct real roots (p < 0 there)
    if np.any(three):
        pp, qq = p[three], q[three]
        m = 2 * np.sqrt(-pp / 3)
        arg = np.clip(3 * qq / (pp * m), -1.0, 1.0)
        th = np.arccos(arg) / 3
        for k in range(3):
            r[three, k] = m * np.cos(th - 2 * np.pi * k / 3) - sh[three]
    one = ~three
    if np.any(one):
        qq, sq = q[one], np.sqrt(np.maximum(disc[one], 0))
        # numerically stable Cardano: u from the larger-magnitude combination
        u = np.cbrt(-qq / 2 - np.copysign(sq, qq))
        v = np.where(u != 0, -p[one] / (3 * np.where(u != 0, u, 1.0)), 0.0)
        r[one, 0] = u + v - sh[one]
    s = r
    for _ in range(4):  # Newton polish (the closed forms lose digits for small β)
        G = ((beta ** 2 * s + 2 * beta * d[:, None]) * s + c1[:, None]) * s - f2
        dG = (3 * beta ** 2 * s + 4 * beta * d[:, None]) * s + c1[:, None]
        s = s - G / np.where(dG != 0, dG, 1.0)
    G = ((beta ** 2 * s + 2 * beta * d[:, None]) * s + c1[:, None]) * s - f2
    scale = np.abs(beta ** 2 * s ** 3) + np.abs(2 * beta * d[:, None] * s ** 2) + \
        np.abs(c1[:, None] * s) + abs(f2)
    bad_pt = np.any(np.isfinite(s) & (np.abs(G) > 1e-9 * scale), axis=1) | \
        ~np.any(np.isfinite(s), axis=1)
    if np.any(bad_pt):  # rare: companion eigenvalues for the few ill-conditioned points
        idx = np.flatnonzero(bad_pt)
        C = np.zeros((len(idx), 3, 3))
        C[:, 0, :] = -np.column_stack([p2[idx], p1[idx], p0[idx]])
        C[:, 1, 0] = 1.0
        C[:, 2, 1] = 1.0
        ev = np.linalg.eigvals(C)
        real = (np.abs(ev.imag) <= 1e-7 * np.maximum(np.abs(ev), 1e-300))
        se = np.where(real, ev.real, np.nan)
        for _ in range(3):
            G = ((beta ** 2 * se + 2 * beta * d[idx, None]) * se + c1[idx, None]) * se - f2
            dG = (3 * beta ** 2 * se + 4 * beta * d[idx, None]) * se + c1[idx, None]
            se = se - G / np.where(dG != 0, dG, 1.0)
        s[idx] = se
    s = np.where(s > 0, s, np.nan)
    return np.sort(s, axis=1)


def hb_amplitude_branches(omega, omega0, mu, alpha, F):
    """All positive HB amplitudes at each Ω [rad]; (n, 3) array sorted ascending, NaN-padded."""
    omega = np.atleast_1d(np.asarray(omega, float))
    a_ref = abs(F) / omega0 ** 2  # static deflection scale
    beta = 0.75 * alpha * a_ref ** 2 / omega0 ** 2
    d = 1 - (omega / omega0) ** 2
    g = 2 * mu * omega / omega0 ** 2
    s = _cubic_roots(beta, d, g, F ** 2 / (omega0 ** 4 * a_ref ** 2))
    return a_ref * np.sqrt(s)


def hb_amplitude_nearest(omega, a_meas, omega0, mu, alpha, F):
    """HB amplitude on the branch nearest (in log) to each measured amplitude [rad]."""
    br = hb_amplitude_branches(omega, omega0, mu, alpha, F)
    la = np.log(np.asarray(a_meas, float))[:, None]
    dist = np.where(np.isfinite(br), np.abs(np.log(np.where(np.isfinite(br), br, 1.0)) - la),
                    np.inf)
    k = np.argmin(dist, axis=1)
    return br[np.arange(len(br)), k]


def hb_amplitude_followed(omega, a_meas, omega0, mu, alpha, F):
    """HB amplitude along the branch a sweep follows, points taken in *time order* [rad].

    Where only one positive root exists it is the answer. A run of consecutive points
    inside the multi-valued (jump) region stays on the stable branch it entered on (the
    upper or the lower root; the middle root is unstable and never followed) until that
    branch ends: an up-sweep of a hardening coupling rides the upper branch up to its
    end and then drops, a down-sweep stays on the lower branch until it ends. Only a
    run that starts the record (no history) takes the stable root nearest the
    measurement. Up and down sweeps in one file are followed jointly in their order.
    """
    br = hb_amplitude_branches(omega, omega0, mu, alpha, F)
    nroot = np.sum(np.isfinite(br), axis=1)
    out = np.where(nroot >= 1, br[:, 0], np.nan)
    multi = nroot >= 2
    if not np.any(multi):
        return out
    la = np.log(np.asarray(a_meas, float))
    for a, b in _true_runs(multi):
        lo = br[a:b, 0]
        hi = np.array([r[np.isfinite(r)][-1] for r in br[a:b]])
        if a == 0:
            ref = la[0]
        else:
            ref = np.log(out[a - 1])
        up = abs(np.log(hi[0]) - ref) < abs(np.log(lo[0]) - ref)
        out[a:b] = hi if up else lo
    return out


def _true_runs(mask):
    m = np.concatenate([[False], mask, [False]]).astype(np.int8)
    d = np.diff(m)
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)))


def n_monotone_runs(x) -> int:
    """Number of monotone runs of a sequence (1: up or down; 2: up then down, …)."""
    d = np.sign(np.diff(np.asarray(x, float)))
    d = d[d != 0]
    return 1 + int(np.sum(d[1:] != d[:-1])) if len(d) else 1


def check_resonance_inside(omega, a, source="<data>"):
    """Raise :class:`~torsionlab.errors.DataError` unless the largest amplitude lies inside
    the frequency range and stands out from the low-frequency end (≥ 1.2×)."""
    from ..errors import DataError
    order = np.argsort(omega)
    w, aa = np.asarray(omega)[order], np.asarray(a)[order]
    k = int(np.argmax(aa))
    if k == len(aa) - 1 or (k == 0 and not np.any(aa < aa[0] / math.sqrt(2))):
        raise DataError("no resonance inside the data: the largest amplitude is at the edge "
                        "of the frequency range", source=source, field="frequency_hz",
                        value=float(w[k] / (2 * np.pi)))
    if k == 0:  # data from the peak upwards: the peak is in them (half-power point above)
        return
    if aa[k] < 1.2 * aa[0]:
        raise DataError("no resonance inside the data: the peak amplitude does not exceed "
                        "the low-frequency amplitude by 20 %", source=source,
                        field="amplitude_rad", value=float(aa[k]))


def peak_seed(omega, a):
    """Linear seed from the peak and the half-power bandwidth: (ω₀, μ, F)."""
    order = np.argsort(omega)
    w, aa = np.asarray(omega)[order], np.asarray(a)[order]
    k = int(np.argmax(aa))
    half = aa[k] / math.sqrt(2)
    lo = np.flatnonzero(aa[:k] < half)
    hi = np.flatnonzero(aa[k:] < half)
    w_lo = np.interp(half, [aa[lo[-1]], aa[lo[-1] + 1]], [w[lo[-1]], w[lo[-1] + 1]]) if lo.size else w[0]
    w_hi = (np.interp(half, [aa[k + hi[0]], aa[k + hi[0] - 1]], [w[k + hi[0]], w[k + hi[0] - 1]])
            if hi.size else w[-1])
    w0 = w[k]
    mu = max(0.5 * (w_hi - w_lo), 1e-4 * w0) / 2  # bandwidth = 2ζω₀ = 2μ
    return float(w0), float(mu), float(2 * mu * w0 * aa[k])


def _residual(p, omega, a, w_ref, a_ref, follow=False):
    w0, mu, beta, lf = p[0] * w_ref, p[1] * w_ref, p[2], p[3]
    alpha = 4 * beta * w0 ** 2 / (3 * a_ref ** 2)
    F = w_ref ** 2 * a_ref * math.exp(lf)
    am = (hb_amplitude_followed if follow else hb_amplitude_nearest)(omega, a, w0, mu, alpha, F)
    r = np.log(am) - np.log(a)
    return np.where(np.isfinite(r), r, 10.0)


def _rho(z, loss):
    """``least_squares``' loss ρ of a scaled residual z (cost = ½ f_scale² Σ ρ(z²))."""
    z2 = z * z
    if loss == "soft_l1":
        return 2 * (np.sqrt(1 + z2) - 1)
    if loss == "huber":
        return np.where(z2 <= 1, z2, 2 * np.sqrt(z2) - 1)
    if loss == "cauchy":
        return np.log1p(z2)
    if loss == "arctan":
        return np.arctan(z2)
    return z2


def _influence(r, loss, f_scale):
    """ψ(r) = d/dr [½ f² ρ(r²/f²)] and ψ'(r) of the loss (ψ = r, ψ' = 1 for least squares)."""
    z2 = (r / f_scale) ** 2
    if loss == "soft_l1":
        return r / np.sqrt(1 + z2), (1 + z2) ** -1.5
    if loss == "huber":
        inside = z2 <= 1
        return np.where(inside, r, f_scale * np.sign(r)), inside.astype(float)
    if loss == "cauchy":
        return r / (1 + z2), (1 - z2) / (1 + z2) ** 2
    if loss == "arctan":
        return r / (1 + z2 ** 2), (1 - 3 * z2 ** 2) / (1 + z2 ** 2) ** 2
    return r, np.ones_like(r)


def _num_jac(x, args):
    """Central-difference Jacobian of the raw (unweighted) log residuals at x."""
    steps = np.array([1e-6 * max(abs(x[0]), 1e-3), 1e-6 * max(abs(x[1]), 1e-4),
                      1e-6 * max(abs(x[2]), 1e-2), 1e-6])
    cols = []
    for k, h in enumerate(steps):
        xp, xm = x.copy(), x.copy()
        xp[k] += h
        xm[k] -= h
        cols.append((_residual(xp, *args) - _residual(xm, *args)) / (2 * h))
    return np.column_stack(cols)


def _lin_cov(J, s2, rcond=1e-10):
    """``s²(JᵀJ)⁻¹`` by SVD; a parameter loading on a singular direction (σ < rcond·σ_max)
    gets an infinite variance when the data have any scatter (s² > 0), i.e. it is not
    identified; exact data (s² = 0) give zero."""
    U, sv, Vt = np.linalg.svd(J, full_matrices=False)
    good = sv > rcond * sv[0]
    inv = (Vt[good].T / sv[good] ** 2) @ Vt[good]
    cov = s2 * inv
    if s2 > 0 and not np.all(good):
        weak = np.any(np.abs(Vt[~good]) > 1e-3, axis=0)
        cov[weak, :] = np.nan
        cov[:, weak] = np.nan
    return cov


def _to_phys(p, w_ref, a_ref):
    w0 = p[0] * w_ref
    return np.array([w0, p[1] * w_ref, 4 * p[2] * w0 ** 2 / (3 * a_ref ** 2),
                     w_ref ** 2 * a_ref * math.exp(p[3])])


def _jac_phys(p, w_ref, a_ref):
    """∂(ω₀, μ, α, F)/∂p for the delta method."""
    T = np.zeros((4, 4))
    T[0, 0] = w_ref
    T[1, 1] = w_ref
    T[2, 0] = 8 * p[2] * p[0] * w_ref ** 2 / (3 * a_ref ** 2)
    T[2, 2] = 4 * (p[0] * w_ref) ** 2 / (3 * a_ref ** 2)
    T[3, 3] = w_ref ** 2 * a_ref * math.exp(p[3])
    return T


def tip_to_p(q, w_ref, a_ref):
    """Tip coordinates → the fit's scaled parameters p = (ω₀/ω_ref, μ/ω_ref, β, ln F').

    ``q = (ω₀/ω_ref, Ω_tip/ω_ref, ln(a_tip/a_ref), ln F')``: the resonance tip (the end of
    the upper branch, up to O(μ)) on the backbone ``Ω_tip² = ω₀² + ¾α a_tip²`` where the
    damping limits the amplitude, ``a_tip = F/(2μΩ_tip)``; so ``μ = F/(2Ω_tip a_tip)``
    [1/s] and ``α = (Ω_tip² − ω₀²)/(¾a_tip²)`` [1/(rad²s²)]. In these coordinates the
    jump's position (which points lie on the upper branch) is nearly one coordinate,
    Ω_tip, so a fit that must keep the fold between two given points is nearly a
    box-constrained one; in p the set of parameters with the fold between two points is
    thin and curved, and a trust-region fit stalls at its edge.
    """
    w0, om = q[0] * w_ref, q[1] * w_ref
    at = a_ref * math.exp(q[2])
    F = w_ref ** 2 * a_ref * math.exp(q[3])
    mu = F / (2 * om * at)
    alpha = (om ** 2 - w0 ** 2) / (0.75 * at ** 2)
    return np.array([q[0], mu / w_ref, 0.75 * alpha * a_ref ** 2 / w0 ** 2, q[3]])


def p_to_tip(p, w_ref, a_ref):
    """Inverse of :func:`tip_to_p`: ``u = Ω_tip²`` solves ``u² − ω₀²u − ¾αF²/(4μ²) = 0``
    (the larger root); None where it has no real root (strong softening)."""
    w0, mu, alpha, F = _to_phys(p, w_ref, a_ref)
    disc = w0 ** 4 + 3 * alpha * F ** 2 / (4 * mu ** 2)
    if not (disc >= 0 and mu > 0):
        return None
    u = 0.5 * (w0 ** 2 + math.sqrt(disc))
    if not u > 0:
        return None
    om = math.sqrt(u)
    at = F / (2 * mu * om)
    return np.array([p[0], om / w_ref, math.log(at / a_ref), p[3]])


def fold_to_p(q, w_ref, a_ref):
    """Fold coordinates → the fit's scaled parameters p = (ω₀/ω_ref, μ/ω_ref, β, ln F').

    ``q = (ω₀/ω_ref, Ω_f/ω_ref, t, ln F')`` with Ω_f [rad/s] the *exact* end of the
    resonant (upper) branch — the saddle-node where the HB cubic in ``s = a²ω₀⁴/F²``,
    ``β_n²s³ + 2β_n d s² + (d² + g²)s − 1 = 0`` (``d = 1 − Ω²/ω₀²``, ``g = 2μΩ/ω₀²``,
    ``β_n = ¾αF²/ω₀⁶``), has a double root. Eliminating ``d² + g²`` between the cubic and
    its derivative gives ``y³ + d y² + β_n/2 = 0`` for ``y = β_n s``; with
    ``D = Ω_f²/ω₀² − 1`` and ``y = D t`` the resonant branch's end is the root with
    ``t ∈ (2/3, 1)``, and

        β_n = 2D³t²(1 − t),   g² = D²(3t − 1)(1 − t),   μ = g ω₀²/(2Ω_f),

    hardening for Ω_f > ω₀, softening below (``t → 2/3``: the two folds merge; ``t → 1``:
    the linear limit). A data point lies on the followed upper branch exactly when the
    sweep reaches it before Ω_f, so "the jump between points k and k + 1" is the box
    ``Ω_f ∈ (Ω_k, Ω_{k+1})``.
    """
    w0, om, t = q[0] * w_ref, q[1] * w_ref, q[2]
    F = w_ref ** 2 * a_ref * math.exp(q[3])
    D = om ** 2 / w0 ** 2 - 1
    beta_n = 2 * D ** 3 * t * t * (1 - t)
    g2 = D * D * (3 * t - 1) * (1 - t)
    mu = math.sqrt(max(g2, 0.0)) * w0 ** 2 / (2 * om)
    alpha = 4 * beta_n * w0 ** 6 / (3 * F ** 2)
    return np.array([q[0], mu / w_ref, 0.75 * alpha * a_ref ** 2 / w0 ** 2, q[3]])


def _t_from_ratio(c):
    """t ∈ (2/3, 1) with t(1 − t) = c (the fold amplitude relation), clipped."""
    c = min(max(c, 1e-12), 2 / 9 - 1e-9)
    return min(max(0.5 * (1 + math.sqrt(1 - 4 * c)), 2 / 3 + 1e-6), 1 - 1e-9)


def p_to_fold(p, w_ref, a_ref):
    """Inverse of :func:`fold_to_p` (the model's resonant-branch end), or None where the
    model has no fold. ``D`` solves ``D²(3t−1)(1−t) = 4μ²(1+D)/ω₀²`` with ``t(D)`` from
    ``2D³t²(1−t) = β_n`` (bracketed root)."""
    from scipy.optimize import brentq
    w0, mu, alpha, F = _to_phys(p, w_ref, a_ref)
    beta_n = 0.75 * alpha * F ** 2 / w0 ** 6
    if beta_n == 0 or not mu > 0:
        return None
    sg = 1.0 if beta_n > 0 else -1.0

    def t_of(D):  # t²(1−t) = β_n/(2D³) on (2/3, 1): decreasing from 4/27 to 0
        c = beta_n / (2 * D ** 3)
        lo, hi = 2 / 3, 1.0
        for _ in range(60):
            m = 0.5 * (lo + hi)
            lo, hi = (m, hi) if m * m * (1 - m) > c else (lo, m)
        return 0.5 * (lo + hi)

    def h(D):
        t = t_of(D)
        return D * D * (3 * t - 1) * (1 - t) - 4 * mu ** 2 * (1 + D) / w0 ** 2
    Dmin = sg * 1.5 * abs(beta_n) ** (1 / 3) * (1 + 1e-12)
    if sg < 0 and Dmin <= -1:
        return None
    Dend = max(4 * abs(Dmin), 1.0) if sg > 0 else 1 - 1e-9
    if not Dend > abs(Dmin):
        return None
    Ds = sg * np.geomspace(abs(Dmin), Dend, 80)  # first sign change + → − from the cusp
    hs = np.array([h(D) for D in Ds])
    ch = np.flatnonzero((hs[:-1] > 0) & (hs[1:] <= 0))
    if not ch.size:
        return None
    try:
        D = brentq(h, Ds[ch[0]], Ds[ch[0] + 1], xtol=1e-15, rtol=1e-14)
    except (ValueError, ZeroDivisionError):  # pragma: no cover
        return None
    return np.array([p[0], w0 * math.sqrt(1 + D) / w_ref, t_of(D), p[3]])


def fold_candidates(a, frac=FOLD_MIN_FRACTION):
    """Indices k (time order) after which the measured amplitude drops with
    ``a_k ≥ frac·max(a)``: where a followed upper branch may end (a jump down)."""
    a = np.asarray(a, float)
    return np.flatnonzero((a[1:] < a[:-1]) & (a[:-1] >= frac * a.max()))


def _cell_box(k, omega, lb, ub, w_ref):
    """Bounds of the fold coordinates for the jump between points k and k + 1."""
    o1, o2 = sorted((omega[k], omega[k + 1]))
    lo = np.array([lb[0], o1 * (1 + 1e-9) / w_ref, 2 / 3 + 1e-9, lb[3]])
    hi = np.array([ub[0], o2 * (1 - 1e-9) / w_ref, 1 - 1e-12, ub[3]])
    return lo, hi


def _fold_lsq(q0, box, args, lb, ub, loss, f_scale, max_nfev):
    """``least_squares`` in fold coordinates inside one jump cell (``box``); the result's
    ``x`` is mapped back to p (``q`` kept, ``fold_at_point`` when Ω_f ends on the cell's
    edge), ``status`` −1 when p leaves the fit's search box."""
    w_ref, a_ref = args[2], args[3]
    lo, hi = box
    q0 = np.minimum(np.maximum(q0, lo + 1e-12 * np.abs(lo)), hi - 1e-12 * np.abs(hi))

    def fun(q):
        return _residual(fold_to_p(q, w_ref, a_ref), *args)
    r = least_squares(fun, q0, bounds=(lo, hi), x_scale="jac", diff_step=1e-7,
                      max_nfev=max_nfev, loss=loss, f_scale=f_scale)
    r.q = r.x.copy()
    r.fold_at_point = bool(r.active_mask[1] != 0)
    r.x = fold_to_p(r.x, w_ref, a_ref)
    return _mapped_status(r, lb, ub)


def _mapped_status(r, lb, ub):
    """A transformed-coordinate ``least_squares`` result (``r.x`` already mapped back to p)
    in the form of a p-space one: no active bounds in p, ``status`` −1 when p leaves the fit's
    search box (lb, ub), a spent budget (status 0) counted as a valid trust-region iterate."""
    r.active_mask = np.zeros(4, int)
    if not (np.all(np.isfinite(r.x)) and np.all(r.x > lb) and np.all(r.x < ub)):
        r.status = -1
    elif r.status == 0:  # budget spent: a valid trust-region iterate
        r.status = 1
    return r


def _tip_lsq(q0, args, lb, ub, loss, f_scale, max_nfev):
    """``least_squares`` of the residual in tip coordinates; the result's ``x`` is mapped
    back to p and ``status`` set to −1 when p leaves the fit's search box."""
    w_ref, a_ref = args[2], args[3]

    def fun(q):
        return _residual(tip_to_p(q, w_ref, a_ref), *args)
    r = least_squares(fun, q0, x_scale="jac", diff_step=1e-7, max_nfev=max_nfev, loss=loss,
                      f_scale=f_scale)
    r.x = tip_to_p(r.x, w_ref, a_ref)
    return _mapped_status(r, lb, ub)


def _tip_search(best, args, lb, ub, loss1):
    """Start set over the fold position, first stage (issue 13): tip coordinates.

    With points in a jump region the followed residual is discontinuous wherever the
    model's fold crosses a point, so a fit started with the fold on the wrong side of a
    point stays there (e.g. the drop point of an up-sweep compared with a still-existing
    upper branch: a log residual ≈ 1.8 for a 6× drop), and a fit whose best fold position
    is just past a point stalls at that edge. When the estimate has points in a jump
    region, fits in tip coordinates (:func:`tip_to_p`) start from the estimate and from
    the tip placed between the points of every candidate drop k
    (:func:`fold_candidates`: ``Ω_tip = (Ω_k + Ω_{k+1})/2``, ``a_tip = a_k``, ω₀ and F of
    the estimate), ``FOLD_NFEV`` evaluations each; the lowest continues (400 evaluations)
    and replaces the estimate if its cost is lower. Unconstrained, so a start far off (e.g.
    ω₀ above the data, a softening estimate of hardening data) can move to the right
    side; :func:`_fold_search` then settles the fold's cell exactly. Returns (result,
    number of starts).
    """
    omega, a, w_ref, a_ref, _ = args
    w0, mu, alpha, F = _to_phys(best.x, w_ref, a_ref)
    if not np.any(np.sum(np.isfinite(hb_amplitude_branches(omega, w0, mu, alpha, F)),
                         axis=1) >= 2):
        return best, 0
    starts = []
    q_est = p_to_tip(best.x, w_ref, a_ref)
    if q_est is not None:
        starts.append(q_est)
    for k in fold_candidates(a):
        om = 0.5 * (omega[k] + omega[k + 1])
        starts.append(np.array([best.x[0], om / w_ref, math.log(a[k] / a_ref), best.x[3]]))
    cand = None
    for q0 in starts:
        try:
            r = _tip_lsq(q0, args, lb, ub, loss1, 0.05, FOLD_NFEV)
        except (ValueError, np.linalg.LinAlgError):  # pragma: no cover
            continue
        if r.status > 0 and (cand is None or r.cost < cand.cost):
            cand = r
    if cand is not None:
        try:
            r = _tip_lsq(p_to_tip(cand.x, w_ref, a_ref), args, lb, ub, loss1, 0.05, 400)
            if r.status > 0 and r.cost <= cand.cost:
                cand = r
        except (ValueError, np.linalg.LinAlgError, TypeError):  # pragma: no cover
            pass
        if cand.cost < best.cost:
            best = cand
    return best, len(starts)



def _bracketing_cell(omega, of):
    """Index k of the consecutive points (time order) with Ω_k and Ω_{k+1} on either side of
    the fold Ω_f = ``of`` [rad/s] — the one with Ω_k nearest Ω_f where the sweep crosses it
    more than once — or None."""
    k_best = None
    for k in range(len(omega) - 1):
        if (omega[k] - of) * (omega[k + 1] - of) < 0 and (
                k_best is None or abs(omega[k] - of) < abs(omega[k_best] - of)):
            k_best = k
    return k_best


def _fold_search(best, args, lb, ub, loss1):
    """Start set over the fold position for the branch-followed fit (issue 13).

    With points in a jump region the followed residual is discontinuous wherever the
    model's fold crosses a point, so a fit started with the fold on the wrong side of a
    point stays there (e.g. the drop point of an up-sweep compared with a still-existing
    upper branch: a log residual ≈ 1.8 for a 6× drop), and a fit whose best fold is at a
    point stalls there. When the estimate has points in a jump region, the fit is
    repeated in fold coordinates (:func:`fold_to_p`) in every jump cell
    ``Ω_f ∈ (Ω_k, Ω_{k+1})`` of a candidate drop k (:func:`fold_candidates`) and in the
    estimate's own cell: within a cell the followed residual is smooth and the cell is a
    box, so a best fold at a point is an active bound, not a stall. Start: ω₀ and F of the
    estimate, Ω_f mid-cell (the estimate's own fold in its cell), t from the fold
    amplitude ``a_k`` (``a_f² = F²/(2ω₀⁴D²t(1 − t))``); ``FOLD_NFEV`` evaluations each,
    the lowest continues (400). Returns (result or the estimate, number of cells, the
    winning cell's box or None).
    """
    omega, a, w_ref, a_ref, _ = args
    w0, mu, alpha, F = _to_phys(best.x, w_ref, a_ref)
    n_root = np.sum(np.isfinite(hb_amplitude_branches(omega, w0, mu, alpha, F)), axis=1)
    if not np.any(n_root >= 2):
        return best, 0, None
    cells = {int(k) for k in fold_candidates(a)}
    q_est = p_to_fold(best.x, w_ref, a_ref)
    k_est = None
    if q_est is not None:  # the estimate's own cell: consecutive points around its fold
        k_est = _bracketing_cell(omega, q_est[1] * w_ref)
        if k_est is not None:
            cells.add(k_est)
    a_n = F / w0 ** 2
    cand, cand_box = None, None
    for k in sorted(cells):
        box = _cell_box(k, omega, lb, ub, w_ref)
        if k == k_est:
            q0 = q_est.copy()
        else:
            om = 0.5 * (omega[k] + omega[k + 1])
            D = om ** 2 / w0 ** 2 - 1
            if D == 0:
                continue
            q0 = np.array([best.x[0], om / w_ref,
                           _t_from_ratio(a_n ** 2 / (2 * D * D * a[k] ** 2)), best.x[3]])
        try:
            r = _fold_lsq(q0, box, args, lb, ub, loss1, 0.05, FOLD_NFEV)
        except (ValueError, np.linalg.LinAlgError):  # pragma: no cover
            continue
        if r.status > 0 and (cand is None or r.cost < cand.cost):
            cand, cand_box = r, box
    if cand is not None:
        try:
            r = _fold_lsq(cand.q, cand_box, args, lb, ub, loss1, 0.05, 400)
            if r.status > 0 and r.cost <= cand.cost:
                cand = r
        except (ValueError, np.linalg.LinAlgError):  # pragma: no cover
            pass
        if cand.cost < best.cost:
            return cand, len(cells), cand_box
    return best, len(cells), None


def fold_cell_inner(box, args, loss, f_scale, max_nfev=60):
    """Inner fit of the profile likelihood inside one jump cell, in fold coordinates.

    Returns ``inner(kind, value, p_start) → (cost, p)``: the fit's cost minimised with
    ``kind`` (``"omega0"`` [rad/s], ``"mu"`` [1/s], ``"damping_ratio"``, ``"alpha"``
    [1/(rad²s²)]) held at ``value`` and the fold Ω_f inside the cell ``box`` (the jump
    between the same two points as at the estimate). ω₀ is a fold coordinate; for μ, ζ
    and α the free coordinates are (ω₀, Ω_f, ln F') and t follows in closed form — from
    ``g² = D²(3t − 1)(1 − t)`` (μ, ζ: ``t = (2 + √(1 − 3g²/D²))/3``) or
    ``β_n = 2D³t²(1 − t)`` (α: the largest root of ``t³ − t² + β_n/(2D³) = 0``). Where the
    held value admits no fold at Ω_f (``3g²/D² ≥ 1``, or β_n/(2D³) outside (0, 4/27)) an
    extra residual penalises the distance to the admissible set; a solution with a
    non-zero penalty is rejected (cost ∞). Within the cell the followed residual is
    smooth, so unlike the fit in (ω₀, μ, β, ln F') it does not stall where the fold meets
    a point (raw rig T500: the profile of μ ended at the estimate, an independent
    Nelder–Mead profile is two-sided).
    """
    w_ref, a_ref = args[2], args[3]
    lo, hi = box

    def t_and_pen(kind, value, w0, om, F):
        D = om ** 2 / w0 ** 2 - 1
        if D == 0:
            return 2 / 3 + 1e-9, 1.0
        if kind in ("mu", "damping_ratio"):
            mu = value if kind == "mu" else value * w0
            r = 3 * (2 * mu * om / w0 ** 2) ** 2 / D ** 2
            if r < 1:
                return (2 + math.sqrt(1 - r)) / 3, 0.0
            return 2 / 3 + 1e-9, r - 1 + 1e-9
        beta_n = 0.75 * value * F ** 2 / w0 ** 6
        c = beta_n / (2 * D ** 3)
        if 0 < c < 4 / 27:
            qq = c - 2 / 27
            u = (2 / 3) * math.cos(math.acos(min(max(-13.5 * qq, -1.0), 1.0)) / 3)
            return min(max(u + 1 / 3, 2 / 3 + 1e-12), 1 - 1e-15), 0.0
        return (2 / 3 + 1e-9, 27 / 4 * (c - 4 / 27)) if c >= 4 / 27 else (1 - 1e-12, -c + 1e-12)

    def inner(kind, value, p_start):
        q0 = p_to_fold(p_start, w_ref, a_ref)
        if q0 is None:
            return math.inf, None
        q0 = np.minimum(np.maximum(q0, lo + 1e-12 * np.abs(lo)), hi - 1e-12 * np.abs(hi))
        if kind == "omega0":
            fix = value / w_ref
            free = [1, 2, 3]

            def q_of(z):
                return np.array([fix, z[0], z[1], z[2]]), 0.0
        else:
            free = [0, 1, 3]

            def q_of(z):
                w0, om = z[0] * w_ref, z[1] * w_ref
                F = w_ref ** 2 * a_ref * math.exp(z[2])
                t, pen = t_and_pen(kind, value, w0, om, F)
                return np.array([z[0], z[1], t, z[2]]), pen

        def fun(z):
            q, pen = q_of(z)
            r = _residual(fold_to_p(q, w_ref, a_ref), *args)
            return np.append(r, 10.0 * pen)
        r = least_squares(fun, q0[free], bounds=(lo[free], hi[free]), x_scale="jac",
                          diff_step=1e-7, max_nfev=max_nfev, loss=loss, f_scale=f_scale)
        q, pen = q_of(r.x)
        if pen > 0:
            return math.inf, None
        p = fold_to_p(q, w_ref, a_ref)
        rr = _residual(p, *args)
        if loss == "linear":
            return 0.5 * float(rr @ rr), p
        return 0.5 * f_scale ** 2 * float(np.sum(_rho(rr / f_scale, loss))), p
    return inner


def estimate_fold_cell(p, omega, w_ref, a_ref, lb, ub):
    """The jump cell of an estimate: its fold Ω_f (:func:`p_to_fold`) and the two
    consecutive points (time order) it lies between; None without a fold inside the data.

    Returns a dict with ``fold_hz``, ``between_hz`` (the two points' frequencies [Hz]),
    ``at_point`` (Ω_f within 1e-6 relative of one of them: the estimate sits on the edge of
    its cell — a point observed on the upper branch that the fold just reaches, the
    likelihood's constraint active) and ``box`` (fold-coordinate bounds of the cell).
    """
    q = p_to_fold(p, w_ref, a_ref)
    if q is None:
        return None
    of = q[1] * w_ref
    k_best = _bracketing_cell(omega, of)
    if k_best is None:
        return None
    pts = (float(omega[k_best]), float(omega[k_best + 1]))
    return {"fold_hz": float(of / (2 * np.pi)),
            "between_hz": [x / (2 * np.pi) for x in pts],
            "at_point": bool(min(abs(of / x - 1) for x in pts) < 1e-6),
            "box": _cell_box(k_best, omega, lb, ub, w_ref)}


def _fold_polish(r, x0, box, args, lb, ub, loss, f_scale, max_nfev):
    """With a jump cell found (``box``), the same pass also in fold coordinates inside the
    cell from ``x0``; the lower cost of the two is kept."""
    if box is None:
        return r
    q0 = p_to_fold(x0, args[2], args[3])
    if q0 is None:
        return r
    try:
        rt = _fold_lsq(q0, box, args, lb, ub, loss, f_scale, max_nfev)
    except (ValueError, np.linalg.LinAlgError):  # pragma: no cover
        return r
    return rt if rt.status > 0 and rt.cost < r.cost else r


def hb_fit(omega, a, *, seed=None, loss: str = "soft_l1", inertia=None, source="<data>",
           paper=None, confidence: float = 0.95, branch: str = "nearest",
           intervals: str = "auto") -> IdentificationResult:
    """Fit ω₀, μ, α, F of the HB amplitude equation to measured amplitudes.

    Parameters
    ----------
    omega : array_like
        Excitation angular frequency Ω [rad/s].
    a : array_like
        Zero-to-peak twist amplitude [rad], positive.
    seed : tuple, optional
        Extra start ``(ω₀ [rad/s], μ [1/s], α [1/(rad²s²)], F [rad/s²])``, e.g. the paper's estimate.
    loss : str
        ``least_squares`` loss of the second pass (``"linear"`` for plain LS).
    inertia : float, optional
        Effective inertia of the twist coordinate [kg·m²]; adds stiffness ``Jω₀²``
        [N·m/rad] and damping ``2μJ`` [N·m·s/rad].
    paper : PaperResult, optional
        Reported beside the estimate.
    branch : {"nearest", "follow"}
        Which HB root a point in the jump region is compared with: the one nearest the
        measurement, or (``"follow"``, points in time order) the branch the sweep
        follows (:func:`hb_amplitude_followed`).
    intervals : {"auto", "wald", "profile"}
        ``"auto"``: linearised intervals unless the rule of :mod:`.profile` asks for the
        profile likelihood; or always one of them.

    Raises
    ------
    FitError
        No start converges, or the optimum lies on a bound / outside the data range.
    """
    omega = np.asarray(omega, float)
    a = np.asarray(a, float)
    n = len(a)
    a_ref = float(np.max(a))
    w0p, mup, Fp = peak_seed(omega, a)
    w_ref = w0p
    starts = []
    for beta in (0.0, 0.05, -0.05, 0.2, -0.2):
        starts.append([w0p / w_ref, mup / w_ref, beta, math.log(Fp / (w_ref ** 2 * a_ref))])
    if seed is not None:
        w0s, mus, als, Fs = seed
        if all(np.isfinite([w0s, mus, als, Fs])) and w0s > 0 and mus > 0 and Fs > 0:
            starts.insert(0, [w0s / w_ref, mus / w_ref, 0.75 * als * a_ref ** 2 / w0s ** 2,
                              math.log(Fs / (w_ref ** 2 * a_ref))])
    lb = [omega.min() / w_ref * 0.5, 1e-7, -5.0, -30.0]
    ub = [omega.max() / w_ref * 2.0, 2.0, 5.0, 30.0]
    follow = branch == "follow"
    # the multi-start runs with the nearest-root residual (continuous in the parameters);
    # branch following (discontinuous where the model's jump crosses a point) refines it
    args = (omega, a, w_ref, a_ref, False)
    # large files: the multi-start runs on an evenly spaced subsample (in measured order,
    # so branch following is unchanged); the best start is then polished on every point
    if n > MAX_START_POINTS:
        sub = np.unique(np.linspace(0, n - 1, MAX_START_POINTS).round().astype(int))
        args_start = (omega[sub], a[sub], w_ref, a_ref, False)
    else:
        args_start = args
    best = None
    loss1 = "linear" if loss == "linear" else "soft_l1"
    for x0 in starts:
        x0 = np.clip(x0, np.array(lb) + 1e-9, np.array(ub) - 1e-9)
        try:  # first pass robust with a generous scale (5 % amplitude error)
            r1 = least_squares(_residual, x0, args=args_start, bounds=(lb, ub), x_scale="jac",
                               diff_step=1e-7, max_nfev=START_NFEV, loss=loss1, f_scale=0.05)
        except (ValueError, np.linalg.LinAlgError):  # pragma: no cover
            continue
        if best is None or r1.cost < best.cost:
            best = r1
    if best is not None and best.status == 0:  # budget exhausted: continue once
        best = least_squares(_residual, best.x, args=args_start, bounds=(lb, ub),
                             x_scale="jac", diff_step=1e-7, max_nfev=800, loss=loss1,
                             f_scale=0.05)
    # a start still improving when its budget is spent (status 0; the nearest-root residual
    # has kinks inside a jump region, where trust-region steps get short) is a valid
    # trust-region iterate: the passes below polish it, the bound/range checks and the
    # intervals judge the result; only an error status or no start at all fails
    if best is None or best.status < 0:
        raise FitError("harmonic-balance fit did not converge", source=source,
                       field="amplitude_rad", value=None if best is None else best.message)
    if args_start is not args:
        best = least_squares(_residual, best.x, args=args, bounds=(lb, ub), x_scale="jac",
                             diff_step=1e-7, max_nfev=200, loss=loss1, f_scale=0.05)
    n_fold_starts, cell = 0, None
    if follow:
        args = (omega, a, w_ref, a_ref, True)
        try:
            rf = least_squares(_residual, best.x, args=args, bounds=(lb, ub), x_scale="jac",
                               diff_step=1e-7, max_nfev=400, loss=loss1, f_scale=0.05)
            if rf.status > 0:
                best = rf
        except (ValueError, np.linalg.LinAlgError):  # pragma: no cover
            pass
        best, n_tip = _tip_search(best, args, lb, ub, loss1)
        best, n_cells, cell = _fold_search(best, args, lb, ub, loss1)
        n_fold_starts = n_tip + n_cells
    r1 = best
    fs = 0.05
    sig = 1.4826 * np.median(np.abs(r1.fun - np.median(r1.fun)))
    res = r1
    if loss != "linear":
        fs = max(2 * sig, 1e-6)
        res = least_squares(_residual, r1.x, args=args, bounds=(lb, ub), x_scale="jac",
                            diff_step=1e-7, loss=loss, f_scale=fs, max_nfev=400)
        res = _fold_polish(res, r1.x, cell, args, lb, ub, loss, fs, 400)
        if res.status == 0:  # budget exhausted: trust-region steps only lower the cost
            res.status = 1
        if res.status <= 0:
            raise FitError("robust harmonic-balance fit did not converge", source=source,
                           field="amplitude_rad", value=res.message)
    loss_used = loss
    if loss != "linear" and 4 < n < 4 + SMALL_DOF:
        # few points: the MAD scale that sets the robust loss is too noisy (and shrunk by
        # the n−4 degrees of freedom), so without outliers (every residual within
        # OUTLIER_SIGMAS robust standard deviations, MAD scale × √(n/(n−4))) the final
        # estimate is plain least squares, with exact-F profile intervals; with an
        # outlier the robust estimate is kept
        rr = res.fun
        sig_r = 1.4826 * np.median(np.abs(rr - np.median(rr))) * math.sqrt(n / (n - 4))
        if sig_r > 0 and np.max(np.abs(rr)) <= OUTLIER_SIGMAS * sig_r:
            try:
                rl = least_squares(_residual, res.x, args=args, bounds=(lb, ub),
                                   x_scale="jac", diff_step=1e-7, max_nfev=200)
                rl = _fold_polish(rl, res.x, cell, args, lb, ub, "linear", 1.0, 200)
                if rl.status >= 0 and np.all(rl.active_mask == 0) and rl.cost <= \
                        0.5 * float(_residual(res.x, *args) @ _residual(res.x, *args)):
                    res, loss_used = rl, "linear"
            except (ValueError, np.linalg.LinAlgError):  # pragma: no cover
                pass
    if np.any(res.active_mask != 0):
        raise FitError("harmonic-balance fit ended on a parameter bound (no identifiable "
                       "resonance)", source=source, field="amplitude_rad",
                       value=[float(x) for x in _to_phys(res.x, w_ref, a_ref)])
    phys = _to_phys(res.x, w_ref, a_ref)
    w0, mu, alpha, F = phys
    # ω₀ inside the data, or (data from the peak upwards, a hardening peak lies above ω₀)
    # within a few half-power bandwidths below the lowest frequency
    if not (omega.min() - 5 * mu < w0 < omega.max()):
        raise FitError("identified natural frequency lies outside the measured range",
                       source=source, field="frequency_hz", value=float(w0 / (2 * np.pi)))
    r = _residual(res.x, *args)
    dof = max(n - 4, 1)
    floss = loss_used
    fsc = fs if loss_used != "linear" else 1.0
    # M-estimator scale (Huber's sandwich): cov = [Σψ²/(n−4)]/mean(ψ')² (JᵀJ)⁻¹ with ψ the
    # loss's influence function; = s²(JᵀJ)⁻¹ for plain least squares. The profile statistic
    # 2ΔC·mean(ψ')/[Σψ²/(n−4)] is on the same scale (t² at the Wald end points if linear).
    psi, dpsi = _influence(r, floss, fsc)
    m2 = float(psi @ psi) / dof
    wpr = float(np.mean(dpsi))
    s2 = m2 / wpr ** 2 if wpr > 0 else float(r @ r) / dof
    J = _num_jac(res.x, args)
    cov_p = _lin_cov(J, s2)
    T = _jac_phys(res.x, w_ref, a_ref)
    cov = T @ cov_p @ T.T
    se = np.sqrt(np.clip(np.diag(cov), 0, None))
    tq = stats.t.ppf(0.5 + confidence / 2, dof)
    la = np.log(a)
    r2 = 1 - float(r @ r) / float(np.sum((la - la.mean()) ** 2))
    names = ["omega0", "mu", "alpha", "forcing"]
    units = ["rad/s", "1/s", "1/(rad^2 s^2)", "rad/s^2"]
    gz = np.array([-mu / w0 ** 2, 1 / w0, 0, 0])
    z_se = float(np.sqrt(max(gz @ cov @ gz, 0))) if np.all(np.isfinite(cov[:2, :2])) else math.nan
    # intervals: linearised (Wald) unless the stated rule asks for the profile likelihood
    ival = {"omega0": (w0, se[0]), "mu": (mu, se[1]), "damping_ratio": (mu / w0, z_se),
            "alpha": (alpha, se[2])}
    wald = {k: (v - tq * e, v + tq * e) for k, (v, e) in ival.items()}

    # the intervals profile the fit's own objective (followed branch when the sweep is
    # followed, with points in a jump region): which branch such a point is on is
    # information; the followed residual jumps where a fold crosses a point, so the
    # profile's inner fits then start twice (see .profile)
    # (the fold must lie between the last point on the upper branch and the first after
    # the drop). Without a point in a jump region at the estimate the nearest-root
    # residual (the same there, and continuous in the parameters) is profiled instead,
    # so that a fold of the model crossing a point does not cut the profile short.
    p_hat = res.x
    w0_, mu_, al_, F_ = _to_phys(res.x, w_ref, a_ref)
    n_multi = int(np.sum(np.sum(np.isfinite(
        hb_amplitude_branches(omega, w0_, mu_, al_, F_)), axis=1) >= 2))
    jump = follow and n_multi > 0
    fold_info = estimate_fold_cell(res.x, omega, w_ref, a_ref, lb, ub) if jump else None
    args_n = args if jump else (omega, a, w_ref, a_ref, False)

    def cost_fn(p):
        rr = _residual(p, *args_n)
        if floss == "linear":
            return 0.5 * float(rr @ rr)
        return 0.5 * fsc ** 2 * float(np.sum(_rho(rr / fsc, floss)))
    c_min = cost_fn(p_hat)
    s2_lr = m2 / wpr if wpr > 0 else s2  # 2ΔC / s2_lr is the likelihood-ratio statistic
    from .profile import curvature_ratios, profile_intervals, profile_rule
    curv = curvature_ratios(cost_fn, p_hat, np.where(np.isfinite(cov_p), cov_p, 0.0), s2_lr, tq,
                            c_min, w_ref, 4 * w_ref ** 2 / (3 * a_ref ** 2)) if s2 > 0 else {}
    reasons = profile_rule(J=J, cov_phys=cov, n=n, dof=dof, omega=omega, w0=w0, mu=mu,
                           wald=wald, positive_ok=("omega0", "mu", "damping_ratio"),
                           curvature=curv) if s2 > 0 else []
    if intervals == "wald" or (intervals == "auto" and (
            math.sqrt(max(s2, 0.0)) < 1e-9 or (dof >= ASYMPTOTIC_DOF and np.all(np.isfinite(cov))))):
        # exact data (scatter at rounding level: the likelihood ratio is numerical noise)
        # or a large file (the linearisation is the asymptotic answer): Wald
        reasons = []
    elif intervals == "profile" and not reasons and s2 > 0:
        reasons = ["requested (intervals='profile')"]
    ci = dict(wald)
    unbounded = {}
    n_inner = 0
    if reasons:
        inner = fold_cell_inner(fold_info["box"], args_n, floss, fsc) \
            if fold_info is not None else None
        prof, n_inner = profile_intervals(lambda p: _residual(p, *args_n), p_hat, cov_p, s2_lr, tq,
                                          c_min, floss, fsc, lb, ub, w_ref, a_ref,
                                          two_starts=jump, inner=inner)
        for k, (lo, hi, blo, bhi) in prof.items():
            ci[k] = (lo, hi)
            if not (blo and bhi):
                side = " and ".join(s for s, b in (("lower", blo), ("upper", bhi)) if not b)
                unbounded[k] = (f"not determined by the data: the profile likelihood stays "
                                f"below its {100 * confidence:.0f} % threshold up to the "
                                f"admissible limit on the {side} side (a positive quantity "
                                "consistent with zero, or the search bound)")
            v, e = ival[k]
            if not np.isfinite(e) and np.isfinite(lo) and np.isfinite(hi):
                ival[k] = (v, (hi - lo) / (2 * tq))  # equivalent standard error
    params = {}
    for nm, v, e, u in zip(names, phys, se, units):
        if nm in ci:
            e = ival[nm][1]
            lo, hi = ci[nm]
        else:
            lo, hi = v - tq * e, v + tq * e
        params[nm] = Parameter(nm, float(v), float(e), float(lo), float(hi), u)
    f_se = params["omega0"].stderr / (2 * np.pi)
    params["natural_frequency_hz"] = Parameter("natural_frequency_hz", w0 / (2 * np.pi), f_se,
                                               ci["omega0"][0] / (2 * np.pi),
                                               ci["omega0"][1] / (2 * np.pi), "Hz")
    params["damping_ratio"] = Parameter("damping_ratio", mu / w0, ival["damping_ratio"][1],
                                        ci["damping_ratio"][0], ci["damping_ratio"][1], "1")
    if inertia is not None:  # monotone maps of omega0 and mu: the intervals map exactly
        k = inertia * w0 ** 2
        k_se = 2 * inertia * w0 * params["omega0"].stderr
        params["stiffness_Nm_per_rad"] = Parameter("stiffness_Nm_per_rad", k, k_se,
                                                   inertia * ci["omega0"][0] ** 2,
                                                   inertia * ci["omega0"][1] ** 2, "N m/rad")
        c = 2 * mu * inertia
        c_se = 2 * inertia * params["mu"].stderr
        params["damping_Nms_per_rad"] = Parameter("damping_Nms_per_rad", c, c_se,
                                                  2 * inertia * ci["mu"][0],
                                                  2 * inertia * ci["mu"][1], "N m s/rad")
    nonlin = 0.75 * alpha * a_ref ** 2 / w0 ** 2
    quality = {"rms_log_residual": float(np.sqrt(np.mean(r ** 2))), "r_squared_log": r2,
               "n_points": n, "dof": dof, "robust_scale": float(sig), "loss": loss_used,
               "nfev": int(res.nfev), "nonlinearity_3alpha_amax2_over_4w0sq": float(nonlin),
               "cost": float(res.cost), "branch": branch,
               "points_in_jump_region": n_multi, "fold_starts": int(n_fold_starts),
               "alpha_sign_determined": bool(not (ci["alpha"][0] <= 0 <= ci["alpha"][1]))}
    if fold_info is not None:
        quality["fold_hz"] = fold_info["fold_hz"]
        quality["fold_between_points_hz"] = fold_info["between_hz"]
        quality["fold_at_data_point"] = fold_info["at_point"]
    prof_keys = ("omega0", "natural_frequency_hz", "stiffness_Nm_per_rad", "mu",
                 "damping_ratio", "damping_Nms_per_rad", "alpha")
    if reasons:
        im = {k: "profile likelihood (F(1, n-4) threshold; the other parameters re-fitted)"
              for k in prof_keys if k in params}
        im["rule"] = reasons
        im["profile_inner_fits"] = int(n_inner)
    else:
        im = {"all": "linearised (Wald, Student t): the stated profile rule did not apply "
                     "(curvature within 15 %, >= 20 dof, >= 5 points within omega0 +/- 2 mu, "
                     "well-conditioned Jacobian)"}
    ni = dict(unbounded)
    for a_, b_ in (("omega0", "natural_frequency_hz"), ("omega0", "stiffness_Nm_per_rad"),
                   ("mu", "damping_Nms_per_rad")):
        if a_ in ni and b_ in params:
            ni[b_] = f"follows from {a_}: " + ni[a_]
    return IdentificationResult(method="harmonic balance (one-term, nonlinear least squares "
                                "on log amplitudes)", params=params, quality=quality,
                                inertia=inertia, paper=paper, source=source,
                                confidence=confidence, cov=cov,
                                omega=omega, amplitude=a, extra_not_identified=ni,
                                interval_method=im)


def cramer_rao(omega, omega0, mu, alpha, F, noise, branch: str = "nearest", a_meas=None):
    """Cramér–Rao bound of (ω₀, μ, α, F) for the amplitude–frequency model.

    Model: ``ln a_i = ln a_HB(Ω_i; θ) + ε_i``, ``ε_i ~ N(0, noise²)`` (multiplicative
    noise as a fraction of the amplitude, the estimator's own residual). The Fisher
    information is ``I = JᵀJ/noise²`` with ``J = ∂ ln a_HB/∂θ`` (central differences,
    on the branch the data follow); the bound on the standard deviation of any unbiased
    estimator is ``sqrt(diag(I⁻¹))``. Returns a dict with ``omega0``, ``mu``, ``alpha``,
    ``forcing``, ``damping_ratio`` and the covariance ``cov``.
    """
    omega = np.asarray(omega, float)
    th = np.array([omega0, mu, alpha, F], float)
    a_ref = a_meas if a_meas is not None else hb_amplitude_nearest(
        omega, hb_amplitude_branches(omega, *th)[:, 0], *th)
    fn = hb_amplitude_followed if branch == "follow" else hb_amplitude_nearest

    def la(p):
        return np.log(fn(omega, a_ref, *p))
    J = np.empty((len(omega), 4))
    for k in range(4):
        h = 1e-6 * max(abs(th[k]), 1e-6 * (abs(th[0]) ** 2 if k == 2 else 1.0))
        if k == 2:
            h = 1e-5 * max(abs(alpha), 1e-3 * omega0 ** 2 / max(np.max(a_ref), 1e-300) ** 2)
        tp, tm = th.copy(), th.copy()
        tp[k] += h
        tm[k] -= h
        J[:, k] = (la(tp) - la(tm)) / (2 * h)
    cov = np.linalg.inv(J.T @ J) * noise ** 2
    g = np.array([-mu / omega0 ** 2, 1 / omega0, 0, 0])
    sd = np.sqrt(np.diag(cov))
    return {"omega0": sd[0], "mu": sd[1], "alpha": sd[2], "forcing": sd[3],
            "damping_ratio": float(np.sqrt(g @ cov @ g)), "cov": cov}
