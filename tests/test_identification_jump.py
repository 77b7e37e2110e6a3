"""A jump on an up-sweep (issue 13): the branch-followed fit reaches the minimum of its own
objective, checked against an independent optimiser, and the tip coordinates it uses.

Design ``jump_up`` of tests/test_identification_statistics.py (hardening ¾αa_lin²/ω₀² =
0.30, the fold between the last two fine points, 3 % noise), development seeds 50000 + s
(never the validation seeds 10000 + s). Before the fold-position start set these seeds
ended in local minima of the followed objective: 50000, 50010, 50023 with ζ −75 % (the
upper branch extended past the drop point, a log residual 1.76 there), 50040 with f0
+14 % (cost 146× a truth-started refit's), 50036 at 3.4× (f0 −1.3 %).
"""
import numpy as np
import pytest
from scipy.optimize import minimize

from test_identification_statistics import F, W0, _design
from torsionlab.identification.compare import noisy_amplitudes
from torsionlab.identification.harmonic_balance import (fold_candidates, hb_amplitude_branches,
                                                        hb_amplitude_followed, hb_fit,
                                                        p_to_tip, tip_to_p)

DEFECT_SEEDS = (50000, 50023, 50036, 50040)


def _objective(w, x, alpha_ref, loss, f_scale):
    """The fit's final objective written independently of the library's residual: the
    followed-branch log residual (:func:`hb_amplitude_followed`, points in time order),
    ``loss`` = least squares or soft_l1 with ``f_scale``, in v = (ln ω₀, ln μ, α/α_ref,
    ln F)."""
    la = np.log(x)

    def cost(v):
        m = hb_amplitude_followed(w, x, np.exp(v[0]), np.exp(v[1]), v[2] * alpha_ref,
                                  np.exp(v[3]))
        r = np.log(m) - la
        r = np.where(np.isfinite(r), r, 10.0)
        if loss == "linear":
            return 0.5 * float(r @ r)
        return f_scale ** 2 * float(np.sum(np.sqrt(1 + (r / f_scale) ** 2) - 1))
    return cost


@pytest.mark.parametrize("seed", DEFECT_SEEDS)
def test_jump_fit_reaches_the_minimum_of_its_objective(seed):
    """The estimate's cost is within 2 % of (or below) the minimum an independent
    Nelder–Mead finds from the truth and from the estimate, and the estimate is within
    the issue's accuracy (f0 1 %, ζ 10 %, α 15 %). For scale: the smooth-model
    Cramér–Rao bound of this design (``cramer_rao(..., branch="follow")``) is f0 0.14 %,
    ζ 5.3 %, α 3.9 %; the estimator's spread over dev seeds 50000–50049 is f0 0.12 %, ζ
    1.8 %, α 2.6 % — below the bound in ζ because the jump's position carries information
    the bound (a differentiable model) does not count."""
    w, a, mu, alpha, noise = _design("jump_up")
    x = noisy_amplitudes(a, noise, seed)
    h = hb_fit(w, x, branch="follow", intervals="wald")
    assert h.quality["points_in_jump_region"] > 0 and h.quality["fold_starts"] > 0
    loss = h.quality["loss"]
    cost = _objective(w, x, alpha, loss, 2 * h.quality["robust_scale"])
    v_hat = [np.log(h.omega0), np.log(h.mu), h.alpha / alpha, np.log(h.forcing)]
    c_hat = cost(v_hat)
    assert c_hat == pytest.approx(h.quality["cost"], rel=1e-6)  # the same objective
    best = min((minimize(cost, v0, method="Nelder-Mead",
                         options={"xatol": 1e-8, "fatol": 1e-12, "maxiter": 1500})
                for v0 in ([np.log(W0), np.log(mu), 1.0, np.log(F)], v_hat)),
               key=lambda r: r.fun)
    assert c_hat <= 1.02 * best.fun, (seed, c_hat, best.fun)
    assert abs(h.omega0 / W0 - 1) < 0.01
    assert abs(h.mu / mu - 1) < 0.10
    assert abs(h.alpha / alpha - 1) < 0.15


def test_tip_coordinates_round_trip_and_locate_the_fold():
    """Tip coordinates (Ω_tip, a_tip on the backbone with a_tip = F/(2μΩ_tip)): the map
    and its inverse agree to rounding, and the upper branch of the HB amplitude equation
    (its cubic's roots, computed independently of the map) ends within μ/4 of Ω_tip
    (measured: 0.04 μ hardening, 0.18 μ softening) — the fold is where the tip coordinate
    says, to a fraction of the half-power bandwidth (jump_up truth: hardening, and a
    softening mirror)."""
    w_ref, a_ref = 151.0, 0.02
    for alpha in (455625000.0, -0.2 * 455625000.0):
        mu = 3.0
        p = np.array([W0 / w_ref, mu / w_ref, 0.75 * alpha * a_ref ** 2 / W0 ** 2,
                      np.log(F / (w_ref ** 2 * a_ref))])
        q = p_to_tip(p, w_ref, a_ref)
        assert np.allclose(tip_to_p(q, w_ref, a_ref), p, rtol=1e-12, atol=1e-14)
        om_tip = q[1] * w_ref
        grid = np.linspace(0.8 * W0, 1.25 * W0, 200001)
        br = hb_amplitude_branches(grid, W0, mu, alpha, F)
        multi = np.sum(np.isfinite(br), axis=1) >= 2
        # the end of the resonant branch: the top of the multi-valued band (hardening),
        # its bottom (softening)
        end = grid[multi].max() if alpha > 0 else grid[multi].min()
        assert abs(end - om_tip) < 0.25 * mu, (alpha, end, om_tip)
        # and the tip amplitude is the branch's largest value
        assert np.exp(q[2]) * a_ref == pytest.approx(np.nanmax(br), rel=1e-3)


def test_fold_candidates_are_the_drops_near_the_top():
    """The candidate jump positions are the time-order drops after a point with at least
    half the largest amplitude: on the noise-free jump_up design exactly the drop between
    the last two fine points."""
    w, a, mu, alpha, noise = _design("jump_up")
    k = fold_candidates(a)
    assert list(k) == [int(np.argmax(a))]
    assert w[k[0]] < w[k[0] + 1]
    br = hb_amplitude_branches(w[k[0]:k[0] + 2], W0, mu, alpha, F)
    assert np.sum(np.isfinite(br[0])) == 3 and np.sum(np.isfinite(br[1])) == 1


def test_t500_interval_two_sided_and_ends_solve_the_likelihood_ratio_equation():
    """Raw rig T500 (data/bench/raw_stepped_up_T500.csv, notebook 50's fit): one point lies
    in the jump region and the estimate's fold sits exactly at the last point observed on
    the upper branch (31.057 Hz; ``fold_at_data_point``: the constraint "that point is on
    the upper branch" is active). The profile of μ there once ended at the estimate (an
    inner fit stalling where the fold meets the point: interval [2.11935, 2.12628] with the
    estimate 2.12628). Now both ends are where the fit's own cost (soft_l1 with the fit's
    scale, followed branch), minimised over ω₀, α, F by an independent Nelder–Mead, has
    risen by t²·s²/2 — the interval is two-sided and is the likelihood-ratio set."""
    import json
    from pathlib import Path

    from scipy import stats
    from torsionlab.identification.harmonic_balance import _influence
    from torsionlab.identification.pipeline import identify, to_frf
    path = Path(__file__).resolve().parents[1] / "data/bench/raw_stepped_up_T500.csv"
    frf = to_frf(path)
    h = identify(frf, inertia=28.0)
    w, x = frf.omega, frf.amplitude_rad
    q = h.quality
    assert q["branch"] == "follow" and q["points_in_jump_region"] == 1
    assert q["fold_at_data_point"] is True
    assert q["fold_between_points_hz"][0] == pytest.approx(31.057, abs=1e-3)
    fs = 2 * q["robust_scale"]
    la = np.log(x)

    def resid(w0, mu, al, Fv):
        r = np.log(hb_amplitude_followed(w, x, w0, mu, al, Fv)) - la
        return np.where(np.isfinite(r), r, 10.0)

    def cost(r):
        return fs ** 2 * float(np.sum(np.sqrt(1 + (r / fs) ** 2) - 1))
    th = (h.omega0, h.mu, h.alpha, h.forcing)
    r0 = resid(*th)
    c_min = cost(r0)
    assert c_min == pytest.approx(q["cost"], rel=1e-6)
    dof = len(w) - 4
    psi, dpsi = _influence(r0, "soft_l1", fs)
    s2 = float(psi @ psi) / dof / float(np.mean(dpsi))
    t2 = stats.t.ppf(0.975, dof) ** 2
    p = h.params["mu"]
    assert p.ci_low < h.mu < p.ci_high
    assert p.ci_high - h.mu > 0.5 * (h.mu - p.ci_low)  # not collapsed onto the estimate
    for end, fas in ((p.ci_low, (1.0,)), (p.ci_high, (1.0, 1.01))):
        # starts: the estimate's ω₀, F, with α also scaled up for the upper end (a larger
        # α extends the upper branch, keeping the point on it when μ is raised); the lowest
        # minimum counts
        r = min((minimize(lambda v: cost(resid(h.omega0 * v[0], end, h.alpha * v[1],
                                               h.forcing * v[2])),
                          [1.0, fa, 1.0], method="Nelder-Mead",
                          options={"xatol": 1e-9, "fatol": 1e-14, "maxiter": 1500})
                 for fa in fas), key=lambda r: r.fun)
        assert 2 * (r.fun - c_min) / s2 == pytest.approx(t2, rel=0.05), end
    # for the record (not asserted): the rig's truth μ = 2.1347 lies above this interval;
    # its one-term HB fold is at 31.044 Hz, 0.04 % below the point the simulated rig was
    # still on the upper branch at (model-form error at the fold, data/bench/VALIDATION.md)
