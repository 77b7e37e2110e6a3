"""The study's fast path (issue 16's rate) against per-sample assess() and the reference rule.

:class:`torsionlab.assessment.sample_kernel.SampleKernel` evaluates many samples of one gear at
once (Gram form of the rank-1 coupling update, the refinement rule on flat arrays). Checked:

* coupling samples through the evaluator's fast path equal one :func:`assess` per sample with the
  same overrides — every component's governing margin (limit/value at the governing point) and
  its pass/fail — for samples whose resonances move far (k_cs × 0.5 … × 2, κ 0.02 … 0.25), on the
  full load, the three part loads, idle, and the misfire case (every cylinder in turn; the
  evaluator sends changed-cylinder cases through the kernel's per-throw path);
* the same refinement rule: the refined speed count of every case equals that of
  :func:`~torsionlab.assessment.core._refine_sets` on the gear's kernel (the reference), and the
  maxima agree to rounding;
* excitation-scatter columns give the same margins through the fast and the reference path;
* the store of base products stays bounded (a small bound forces resets; results unchanged).
"""
import numpy as np
import pandas as pd
import pytest
from threadpoolctl import threadpool_limits

from torsionlab.assessment import assess
from torsionlab.assessment.core import _refine_sets
from torsionlab.assessment.kernel import ResponseCase
from torsionlab.assessment.sample_kernel import SampleKernel, numba_available
from torsionlab.reporting import repo_path
from torsionlab.studies.assessment_evaluator import AssessmentEvaluator

MODEL = str(repo_path("data/paper_powertrain.yaml"))
N_SPEEDS = 150
RTOL = 1e-9          # the same points and equations: equal to rounding (issue: ≤ 0.5 % asked)


def _assess(pt, load_case, k_cs, kappa):
    r = assess(pt, gears=["6"], load_cases=[load_case], n_speeds=N_SPEEDS, coupling_stiffness=k_cs,
               coupling_kappa=kappa, damage=False)
    c = r.components[r.components["counts_in_verdict"]]
    c = c.assign(component=c["name"] + " " + c["quantity"], m=c["margin"].astype(float))
    return c.groupby("component")["m"].min()


def _far_samples(ev):
    k0 = ev.nominal("K7.static_stiffness")
    return pd.DataFrame({"K7.static_stiffness": [k0, 0.5 * k0, 2.0 * k0, 0.8 * k0],
                         "K7.kappa": [0.08, 0.02, 0.25, 0.12]})


@pytest.mark.parametrize("load_case", ["full", "part", "idle", "misfire"])
def test_fast_path_equals_assess_per_sample(load_case):
    ev = AssessmentEvaluator(MODEL, "6", load_case, n_speeds=N_SPEEDS)
    assert ev.fast and ev.sample_kernel() is not None
    inp = _far_samples(ev)
    if load_case in ("idle", "misfire"):
        inp = inp.iloc[[1, 2]].reset_index(drop=True)          # the far-moved samples (run time)
    got = ev(inp)
    coupling = []
    for i in range(len(inp)):
        ref = _assess(ev.powertrain, load_case, inp.iloc[i, 0], inp.iloc[i, 1])
        g = got.iloc[i][ref.index].to_numpy(float)
        r = ref.to_numpy(float)
        assert np.allclose(g, r, rtol=RTOL, equal_nan=True), (load_case, i)
        ok = np.isfinite(r)
        assert np.array_equal(g[ok] >= 1.0, r[ok] >= 1.0)        # the same pass/fail rows
        assert got["worst"].iloc[i] == pytest.approx(np.nanmin(r), rel=RTOL)
        coupling.append(ref[[c for c in ref.index if c.startswith(ev.coupling + " ")]].min())
    # the samples really differ (the coupling's resonances moved): its margins are not one value
    assert np.ptp(coupling) > 0.05 * np.max(coupling)


needs_numba = pytest.mark.skipif(not numba_available(), reason="numba not installed (pip install -e '.[fast]')")
ACCELS = ["numpy", pytest.param("numba", marks=needs_numba)]


@pytest.mark.parametrize("accel", ACCELS)
def test_sample_kernel_follows_the_reference_rule_point_for_point(accel):
    ev = AssessmentEvaluator(MODEL, "6", "full", n_speeds=N_SPEEDS)
    sh = ev._setup()
    ker, ref = sh["kernel"], sh["limits"].refinement
    k0 = ev.nominal("K7.static_stiffness")
    rng = np.random.default_rng(3)
    cases = [ResponseCase(1.0, (), float(k), float(x))
             for k, x in zip(k0 * rng.uniform(0.5, 2.0, 12), rng.uniform(0.02, 0.25, 12))]
    cases.append(ResponseCase(0.5, (3,), None, None))              # a misfire at part load, Eq. 2's κ
    cases.append(ResponseCase(1.0, (), None, None, tuple(np.linspace(0.9, 1.1, 12)),
                              tuple(np.deg2rad(np.linspace(-2.0, 2.0, 12)))))   # scatter: per-throw items
    with threadpool_limits(1):
        S, _, _, U = _refine_sets(ker, sh["grid"], cases, ref["tolerance"], ref["candidate_fraction"],
                                  ref["max_iterations"], values=False)
    um_ref = np.array([np.where(np.isfinite(u), u, np.inf).max(axis=1) for u in U])
    sk = SampleKernel(ker, sh["grid"], ref, accel=accel)
    um, npts, S2 = sk.maxima(cases, chunk=5, speeds=True)           # several chunks
    assert list(npts) == [len(s) for s in S]
    assert all(np.array_equal(a, b) for a, b in zip(S2, S))         # the same refined speeds
    assert np.all(npts > len(sh["grid"]))                          # every case was refined
    assert np.allclose(um, um_ref, rtol=RTOL, atol=0.0, equal_nan=True)
    # a second call (store warm, refinement speeds met before) gives the same
    um2, npts2 = sk.maxima(cases)
    assert np.array_equal(npts2, npts) and np.allclose(um2, um, rtol=1e-12)


def test_scatter_columns_same_through_fast_and_reference_path():
    ev = AssessmentEvaluator(MODEL, "6", "full", n_speeds=N_SPEEDS)
    names = ev.cylinder_names
    rng = np.random.default_rng(5)
    n = 3
    cols = {f"excitation.gain.{c}": 1.0 + 0.1 * rng.standard_normal(n) for c in names}
    cols.update({f"excitation.phase_deg.{c}": 2.0 * rng.standard_normal(n) for c in names})
    cols["K7.static_stiffness"] = ev.nominal("K7.static_stiffness") * np.array([0.7, 1.0, 1.4])
    inp = pd.DataFrame(cols)
    fast = ev(inp)
    slow = AssessmentEvaluator(MODEL, "6", "full", n_speeds=N_SPEEDS, fast=False)(inp)
    assert list(fast.columns) == list(slow.columns)
    assert np.allclose(fast.to_numpy(float), slow.to_numpy(float), rtol=RTOL, equal_nan=True)


def test_store_is_bounded_and_a_reset_changes_nothing():
    ev = AssessmentEvaluator(MODEL, "6", "full", n_speeds=N_SPEEDS)
    sh = ev._setup()
    k0 = ev.nominal("K7.static_stiffness")
    cases = [ResponseCase(1.0, (), k0 * f, 0.08) for f in (0.6, 1.0, 1.7)]
    big = SampleKernel(sh["kernel"], sh["grid"], sh["limits"].refinement)
    ref, _ = big.maxima(cases)
    bound = 400 * big._point_bytes(())                              # ~ the initial grid only
    small = SampleKernel(sh["kernel"], sh["grid"], sh["limits"].refinement, store_bytes=bound)
    for _ in range(3):
        got, _ = small.maxima(cases, chunk=1)
        assert small.nbytes <= 2 * bound + 2 ** 20                   # within the bound (+ capacity slack)
        assert np.allclose(got, ref, rtol=RTOL)
    assert small.resets > 0 and big.resets == 0


def test_pickled_copies_share_one_set_up_per_process():
    """A pool worker gets a pickled copy of the evaluator with every batch: the copies reuse the
    process's set-up (kernel, store) instead of rebuilding it, and give the same margins."""
    import pickle
    ev = AssessmentEvaluator(MODEL, "6", "full", n_speeds=N_SPEEDS)
    inp = _far_samples(ev).iloc[:2]
    a = ev(inp)
    copy = pickle.loads(pickle.dumps(ev))
    assert copy._shared is None
    assert copy._setup() is ev._setup()
    assert copy.sample_kernel() is ev.sample_kernel()
    b = copy(inp)
    assert np.array_equal(a.to_numpy(float), b.to_numpy(float), equal_nan=True)
    other = AssessmentEvaluator(MODEL, "6", "idle", n_speeds=N_SPEEDS)
    assert other._setup() is not ev._setup()                     # another load case, its own


@needs_numba
def test_numba_kernel_equals_the_numpy_kernel_decision_for_decision():
    """The optional compiled Gram stage against the numpy one (the reference) on many samples
    spread over the coupling's tolerance and beyond: the same refined speeds for every case (every
    decision of the rule), the maxima equal to rounding, and through the evaluator the same
    margins; at part load (a second load table) too."""
    ev = AssessmentEvaluator(MODEL, "6", "full", n_speeds=N_SPEEDS)
    sh = ev._setup()
    ker, ref = sh["kernel"], sh["limits"].refinement
    k0 = ev.nominal("K7.static_stiffness")
    rng = np.random.default_rng(11)
    n = 96
    ks = k0 * np.exp(rng.uniform(np.log(0.5), np.log(2.0), n))
    xs = rng.uniform(0.02, 0.25, n)
    cases = [ResponseCase(1.0, (), float(k), float(x)) for k, x in zip(ks, xs)]
    cases += [ResponseCase(0.5, (), float(k), None) for k in ks[:8]]     # Eq. 2's κ, another load
    a = SampleKernel(ker, sh["grid"], ref, accel="numpy")
    b = SampleKernel(ker, sh["grid"], ref, accel="numba")
    ua, na, Sa = a.maxima(cases, speeds=True)
    ub, nb, Sb = b.maxima(cases, speeds=True)
    assert np.array_equal(na, nb)
    assert all(np.array_equal(x, y) for x, y in zip(Sa, Sb))
    assert np.all(na > len(sh["grid"]))
    # the same expressions, the 4-term products rounded in another order (the numpy form's BLAS):
    # rounding of the Gram form's |T|^2 (measured <= 1.3e-15 relative on 2000 cases)
    assert np.allclose(ub, ua, rtol=1e-14, atol=0.0, equal_nan=True)
    assert np.array_equal(np.isfinite(ua), np.isfinite(ub))
    inp = _far_samples(ev)
    fast_np = ev(inp)
    fast_nb = AssessmentEvaluator(MODEL, "6", "full", n_speeds=N_SPEEDS, kernel="numba")(inp)
    assert list(fast_np.columns) == list(fast_nb.columns)
    assert np.allclose(fast_nb.to_numpy(float), fast_np.to_numpy(float), rtol=1e-14, atol=0.0, equal_nan=True)


def test_kernel_option_is_checked():
    with pytest.raises(ValueError):
        AssessmentEvaluator(MODEL, "6", "full", n_speeds=N_SPEEDS, kernel="fortran")
    if not numba_available():
        with pytest.raises(ImportError):
            AssessmentEvaluator(MODEL, "6", "full", n_speeds=N_SPEEDS, kernel="numba")
