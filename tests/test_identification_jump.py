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
    the issue's accuracy (f0 1 %, ζ 10 %, α 15 %; at 3 % noise the Cramér–Rao spread of
    this design is f0 ≈ 0.1 %, ζ ≈ 2 %, α ≈ 3 %)."""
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
