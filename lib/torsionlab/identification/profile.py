"""Profile-likelihood intervals for the harmonic-balance amplitude fit (issue 13 item 2).

The linearised (Wald) interval ``θ̂ ± t·se`` of :func:`~.harmonic_balance.hb_fit` assumes
the log-amplitude residual is linear in the parameters over the interval. Where it is not
(few points, light damping — few points inside the half-power band —, a parameter near a
bound, a near-singular Jacobian) the interval is replaced by the profile-likelihood
interval

    { ψ : 2 [C(ψ) − C(ψ̂)] / s² ≤ t²_{n−4, 0.975} }

where ``C(ψ)`` is the fit's cost (``least_squares``' ``cost`` with the fit's own loss)
minimised over the other three parameters with ψ held fixed, and ``s² = Σr²/(n − 4)``.
For a model linear in its parameters this is exactly the Student-t interval (the F(1, n−4)
test); for the non-linear amplitude equation it follows the likelihood's real shape, and
it respects the admissible range (ω₀, μ, ζ > 0) by construction.

Rule (stated in the result's ``interval_method``): the profile is computed for ω₀, μ, ζ
and α when any of

* the Jacobian's condition number exceeds ``1e6`` or the Wald covariance is not finite;
* fewer than 20 degrees of freedom (``n − 4 < 20``);
* fewer than 5 points lie inside the half-power band ``|Ω − ω₀| ≤ μ``(× 2, i.e. within
  ``ω₀ ± 2μ``) (light damping: the peak's shape rests on a few points);
* a Wald interval of a positive quantity reaches zero (a parameter near its bound);
* the curvature check fails: the likelihood-ratio statistic evaluated at the Wald end
  points along the linearised profile path differs from its nominal ``t²`` by more than
  15 % (the quadratic approximation does not hold over the interval).

Otherwise the Wald interval is kept (it then agrees with the profile to within that check).
The rule is not applied (Wald kept) to exact data (residual scale below 1e-9: the
likelihood ratio is rounding noise) nor from 1000 degrees of freedom on (the asymptotic
regime; a file of 1e5 points would otherwise pay for dozens of re-fits), unless the Wald
covariance is not finite.

Jumps: with points in a jump region the fit's residual follows the branch and is
discontinuous where the model's fold crosses a point; each inner fit is then repeated in
fold coordinates inside the estimate's jump cell (``inner``, see
:func:`~.harmonic_balance.fold_cell_inner`) and the lower cost is used, so the profile is
not cut short where the set of parameters keeping the fold between the same two points is
thin in (ω₀, μ, β, ln F) (raw rig T500: the μ interval once ended at the estimate).

Inner fits: each starts on the linearised profile path from the nearest point already
profiled. A point that comes out *outside* the interval from that start alone is
re-fitted from the last solution inside the interval and the lower cost is kept (also
when the path start leaves the search box). The linearised path is unreliable exactly
where the profile is needed: with light damping the covariance is dominated by the point
next to a fold (near-vertical amplitude slope), the path then drives μ below zero or the
inner fit runs out of budget, and that spurious large statistic used to end the interval
(light damping, seed 10005: a zero-width f0 interval with the truth's statistic 1.2 <
4.17). The confirmation can only lower a statistic, i.e. only widen an interval that an
unconverged inner fit had cut short.

"Not identified" (stated criterion): a parameter is not identified when its profile does
not reach the threshold on one side inside the admissible range — a positive quantity
that stays consistent with the data as it tends to zero (or to the fit's search bound),
α that stays consistent up to the search bound ``|¾α a_max²/ω₀²| = 5`` — or when neither
the information matrix nor the profile bounds it. A finite interval that contains α = 0
is a determined interval (the data bound |α|; they do not fix its sign): α is then
reported with that interval and ``alpha_sign_determined: false``.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import least_squares

__all__ = ["profile_rule", "profile_intervals", "PROFILED"]

#: quantities profiled, in the order of the parameter vector's transformed coordinate
PROFILED = ("omega0", "mu", "damping_ratio", "alpha")

CURVATURE_TOL = 0.15
MIN_DOF = 20
MIN_BAND_POINTS = 5
COND_MAX = 1e6


def _to_q(p, kind, c_a):
    """Parameter vector p = (ω₀/ω_ref, μ/ω_ref, β, ln F') → q with the profiled quantity
    (scaled) in slot ``idx``; returns (q, idx)."""
    q = np.array(p, float)
    if kind == "omega0":
        return q, 0
    if kind == "mu":
        return q, 1
    if kind == "damping_ratio":
        q[1] = p[1] / p[0]
        return q, 1
    q[2] = c_a * p[2] * p[0] ** 2  # alpha (physical)
    return q, 2


def _from_q(q, kind, c_a):
    p = np.array(q, float)
    if kind == "damping_ratio":
        p[1] = q[1] * q[0]
    elif kind == "alpha":
        p[2] = q[2] / (c_a * q[0] ** 2)
    return p


def _phys_value(q, kind, w_ref):
    """The profiled physical quantity from q's slot (ω₀ and μ scaled by ω_ref)."""
    if kind in ("omega0", "mu"):
        return q[0 if kind == "omega0" else 1] * w_ref
    return q[1] if kind == "damping_ratio" else q[2]


def profile_rule(*, J, cov_phys, n, dof, omega, w0, mu, wald, positive_ok, curvature):
    """Reasons to use the profile instead of the Wald interval (empty list: Wald kept).

    ``wald``: name → (low, high); ``curvature``: name → the two ratios of the
    likelihood-ratio statistic at the Wald end points to t².
    """
    reasons = []
    sv = np.linalg.svd(J, compute_uv=False)
    cond = sv[0] / sv[-1] if sv[-1] > 0 else math.inf
    if not np.all(np.isfinite(cov_phys)) or cond > COND_MAX:
        reasons.append(f"near-singular Jacobian (condition number {cond:.3g} > {COND_MAX:g})")
    if dof < MIN_DOF:
        reasons.append(f"few points ({n} points, {dof} degrees of freedom < {MIN_DOF})")
    nb = int(np.sum(np.abs(np.asarray(omega) - w0) <= 2 * mu))
    if nb < MIN_BAND_POINTS:
        reasons.append(f"light damping: {nb} points within omega0 +/- 2 mu (< {MIN_BAND_POINTS})")
    for k, (lo, hi) in wald.items():
        if k in positive_ok and not lo > 0:
            reasons.append(f"{k}: Wald interval reaches zero (near the bound)")
    for k, rat in curvature.items():
        if not all(np.isfinite(rat)) or max(abs(r - 1) for r in rat) > CURVATURE_TOL:
            reasons.append(f"{k}: likelihood ratio at the Wald end points {rat[0]:.2f}, "
                           f"{rat[1]:.2f} of nominal (curvature > {CURVATURE_TOL:.0%})")
    return reasons


def _quantity_gradient(p_hat, kind, c_a):
    """Gradient of the profiled quantity ``q[idx]`` of ``kind`` with respect to the 4 fit
    parameters p, by central differences (step 1e-7 relative, at least 1e-10)."""
    idx = _to_q(p_hat, kind, c_a)[1]
    g = np.empty(4)
    for j in range(4):
        h = 1e-7 * max(abs(p_hat[j]), 1e-3)
        pp, pm = p_hat.copy(), p_hat.copy()
        pp[j] += h
        pm[j] -= h
        g[j] = (_to_q(pp, kind, c_a)[0][idx] - _to_q(pm, kind, c_a)[0][idx]) / (2 * h)
    return g


def curvature_ratios(cost_fn, p_hat, cov_p, s2, tq, c_min, w_ref, c_a):
    """Likelihood-ratio statistic at the Wald end points along the linearised profile path,
    divided by its nominal value t² (1 for a model linear in its parameters).

    The path for a quantity ψ = g(p) is ``p̂ + δ·Σ∇g/(∇gᵀΣ∇g)`` (the conditional mean of the
    other parameters in the quadratic approximation) with ``δ = ±t·se_ψ``.
    """
    out = {}
    for kind in PROFILED:
        g = _quantity_gradient(p_hat, kind, c_a)
        var = float(g @ cov_p @ g)
        if not (np.isfinite(var) and var > 0):
            out[kind] = (math.nan, math.nan)
            continue
        d = cov_p @ g / var
        r = []
        for sgn in (-1, 1):
            p = p_hat + sgn * tq * math.sqrt(var) * d
            r.append(2 * (cost_fn(p) - c_min) / s2 / tq ** 2)
        out[kind] = tuple(r)
    return out


def _side(kind, sgn, p_hat, cov_p, s2, tq, c_min, resid, loss, f_scale, lb, ub, c_a, w_ref,
          positive, max_iter=14, max_nfev=60, two_starts=False, inner=None):
    """One side of the profile interval of ``kind``: (limit, bounded, n_inner)."""
    q_hat, idx = _to_q(p_hat, kind, c_a)
    free = [j for j in range(4) if j != idx]
    g = _quantity_gradient(p_hat, kind, c_a)
    var = float(g @ cov_p @ g)
    se = math.sqrt(var) if np.isfinite(var) and var > 0 else 0.1 * max(abs(q_hat[idx]), 1e-6)
    lbq, ubq = np.array(lb, float), np.array(ub, float)
    # search limits of the profiled coordinate (the fit's bounds, mapped)
    if kind == "damping_ratio":
        lo_lim, hi_lim = lb[1] / q_hat[0], ub[1] / q_hat[0]
    elif kind == "alpha":
        lo_lim, hi_lim = c_a * lb[2] * q_hat[0] ** 2, c_a * ub[2] * q_hat[0] ** 2
    else:
        lo_lim, hi_lim = lb[idx], ub[idx]
    lim = lo_lim if sgn < 0 else hi_lim
    # free coordinates' bounds in q (ζ, α slots are only profiled, never free)
    lbf, ubf = lbq[free], ubq[free]
    n_inner = 0

    def stat(psi, x0, both=False):
        nonlocal n_inner
        n_inner += 1

        def fun(xf):
            q = np.empty(4)
            q[free] = xf
            q[idx] = psi
            return resid(_from_q(q, kind, c_a))
        best = None
        starts = [x0, x_prev] if (two_starts or both) else [x0]
        k = 0
        while k < len(starts):
            xs = np.clip(starts[k], lbf + 1e-12, ubf - 1e-12)
            k += 1
            try:
                r = least_squares(fun, xs, bounds=(lbf, ubf), x_scale="jac", diff_step=1e-7,
                                  loss=loss, f_scale=f_scale, max_nfev=max_nfev)
            except (ValueError, np.linalg.LinAlgError):  # pragma: no cover
                continue
            if best is None or r.cost < best.cost:
                best = r
            # a point found outside the interval from the linearised-path start alone is
            # confirmed from the last solution inside it: a start far along a wrong
            # linearisation can leave the inner fit unconverged (budget spent) or in a
            # worse local minimum, and that spurious value would end the interval early
            if len(starts) == 1 and 2 * (best.cost - c_min) / s2 > tq ** 2 and \
                    not np.allclose(x_prev, x0):
                starts.append(x_prev)
        if inner is not None:  # jump: the same fit in fold coordinates inside the cell
            q_s = np.empty(4)
            q_s[free] = x0 if best is None else best.x
            q_s[idx] = psi
            try:
                ci, p_i = inner(kind, _phys_value(_with(q_hat, idx, psi), kind, w_ref),
                                _from_q(q_s, kind, c_a))
            except (ValueError, np.linalg.LinAlgError, ZeroDivisionError):  # pragma: no cover
                ci = math.inf
            if np.isfinite(ci) and (best is None or ci < best.cost):
                return 2 * (ci - c_min) / s2, _to_q(p_i, kind, c_a)[0][free]
        if best is None:  # pragma: no cover
            return math.nan, x0
        return 2 * (best.cost - c_min) / s2, best.x

    # start on the linearised path (the conditional mean of the free parameters)
    dq = np.zeros(4)
    if np.isfinite(var) and var > 0:
        dp = cov_p @ g / var
        # q's free coordinates are p's (slot idx replaced), so the path in them is dp[free]
        dq[free] = dp[free]
    psi0 = q_hat[idx]
    pts = [(0.0, 0.0)]  # (distance in se, signed root)
    x_prev = q_hat[free]
    psi_prev = q_hat[idx]
    step = tq  # first trial: the Wald end point
    best_bracket = None
    for _ in range(max_iter):
        psi = psi0 + sgn * step * se
        if (sgn < 0 and psi <= lim) or (sgn > 0 and psi >= lim):
            psi = lim if not positive or sgn > 0 else max(lim, 0.0)
            at_limit = True
        else:
            at_limit = False
        if positive and psi <= 0:
            psi = 1e-9 * abs(psi0)
            at_limit = True
        # start: the linearised path from the nearest point already profiled (with
        # two_starts also that point's own solution: across a fold only one stays feasible)
        x0 = x_prev + dq[free] * (psi - psi_prev)
        # a linearised-path start outside the search box (e.g. μ < 0 when the linearised
        # covariance is dominated by a point at a fold, where the amplitude's slope is
        # near-vertical) is clipped onto the bound, where the inner fit can stall with a
        # spuriously large statistic that then passes for the interval's end: the last
        # solution inside the interval is tried as a second start
        S, x = stat(psi, x0, both=bool(np.any(x0 <= lbf) or np.any(x0 >= ubf)))
        if not np.isfinite(S):
            return math.nan, False, n_inner
        root = math.sqrt(max(S, 0.0))
        dist = abs(psi - psi0) / se
        if abs(root - tq) < 0.01 * tq:
            return _phys_value(_with(q_hat, idx, psi), kind, w_ref), True, n_inner
        if root > tq:
            best_bracket = (dist, root) if best_bracket is None or dist < best_bracket[0] \
                else best_bracket
        if at_limit and root < tq:
            return _phys_value(_with(q_hat, idx, psi), kind, w_ref), False, n_inner
        pts.append((dist, root))
        if root <= tq:  # continue from the last point inside the interval
            x_prev, psi_prev = x, psi
        # secant on the signed root between the last two points (a monotone function)
        (d1, r1), (d2, r2) = pts[-2], pts[-1]
        if r2 > r1 + 1e-12:
            new = min(d2 + (tq - r2) * (d2 - d1) / (r2 - r1), 4 * d2 + 1)
        else:
            new = d2 * 4.0  # flat profile (a too small linearised se): widen fast
        lo_b = max([d for d, r in pts if r < tq], default=0.0)
        hi_b = min([d for d, r in pts if r > tq], default=math.inf)
        if not (lo_b < new < hi_b):  # keep inside the bracket
            new = 0.5 * (lo_b + hi_b) if np.isfinite(hi_b) else max(new, 2 * lo_b, lo_b + 1)
        step = min(new, 1e6)
    # no convergence: report the tightest point known above the threshold, else unbounded
    if best_bracket is not None:
        return _phys_value(_with(q_hat, idx, psi0 + sgn * best_bracket[0] * se), kind,
                           w_ref), True, n_inner
    return math.nan, False, n_inner


def _with(q, idx, v):
    q = np.array(q, float)
    q[idx] = v
    return q


def profile_intervals(resid, p_hat, cov_p, s2, tq, c_min, loss, f_scale, lb, ub, w_ref,
                      a_ref, kinds=PROFILED, two_starts=False, inner=None):
    """Profile-likelihood intervals of ω₀ [rad/s], μ [1/s], ζ and α [1/(rad²s²)].

    Parameters
    ----------
    resid : callable
        Residual vector of the fit as a function of the scaled parameter vector p.
    p_hat, cov_p : ndarray
        The estimate and its linearised covariance (scaled parameters; may hold NaN).
    s2, tq, c_min : float
        Residual variance Σr²/(n − 4), the Student-t quantile, the fit's cost at p̂.
    inner : callable, optional
        ``inner(kind, value, p_start) → (cost, p)``: a second inner fit of the profile at
        ``value`` of ``kind`` (physical units; ω₀ [rad/s], μ [1/s]) — with a jump, the fit
        in fold coordinates inside the estimate's jump cell
        (:func:`~.harmonic_balance.fold_cell_inner`); the lower cost of the two is used.

    Returns
    -------
    dict
        name → ``(low, high, bounded_low, bounded_high)``; an unbounded side carries the
        admissible limit it reached (or NaN).
    int
        Number of inner (3-parameter) fits.
    """
    c_a = 4 * w_ref ** 2 / (3 * a_ref ** 2)
    cov_p = np.where(np.isfinite(cov_p), cov_p, 0.0)
    out, total = {}, 0
    for kind in kinds:
        positive = kind != "alpha"
        lo, blo, n1 = _side(kind, -1, p_hat, cov_p, s2, tq, c_min, resid, loss, f_scale, lb,
                            ub, c_a, w_ref, positive, two_starts=two_starts, inner=inner)
        hi, bhi, n2 = _side(kind, +1, p_hat, cov_p, s2, tq, c_min, resid, loss, f_scale, lb,
                            ub, c_a, w_ref, positive, two_starts=two_starts, inner=inner)
        total += n1 + n2
        out[kind] = (lo, hi, blo, bhi)
    return out, total
