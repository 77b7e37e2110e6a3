"""Excitation scatter in studies, the study file's report counts and the tolerance-report module.

References: the sampled per-cylinder gains and phases against the distributions they were
given (mean, standard deviation, independence, Latin-hypercube strata); the Sobol' indices
of a two-inertia train driven by cylinders on both inertias, whose shaft torque is linear in
the gains with closed-form weights; a linear function with analytic grouped indices.
"""
import math

import numpy as np
import pandas as pd
import pytest
import scipy.stats as st
import yaml

from torsionlab.errors import ModelError
from torsionlab.studies import run_study, study_from_dict, tolerance_inputs
from torsionlab.studies.report import component_margins, failure_table, tolerance_report
from torsionlab.studies.spec import cylinder_names

from helpers import run

V12 = tuple(f"{i}{b}" for i in range(1, 7) for b in "AB")


class FakeEngineEvaluator:
    """An evaluator that reports cylinders and returns a linear function of its inputs."""

    def __init__(self, names=V12, weights=None, b=0.0):
        self.cylinder_names = names
        self.weights = np.ones(len(names)) if weights is None else np.asarray(weights, float)
        self.b = b

    def nominal(self, name):
        return 2.0

    def __call__(self, inputs):
        g = inputs[[f"excitation.gain.{c}" for c in self.cylinder_names]].to_numpy()
        y = 1.0 + g @ self.weights
        if "K1.stiffness" in inputs:
            y = y + self.b * inputs["K1.stiffness"].to_numpy()
        return pd.DataFrame({"out": y})


def scatter_spec(**extra):
    data = {"model": "m.yaml", "samples": 20000, "seed": 11,
            "excitation_scatter": {"cylinder_gain": {"dist": "normal", "rel_sd": 0.04},
                                   "cylinder_phase_deg": {"dist": "uniform", "low": -3.0, "high": 3.0}}}
    data.update(extra)
    return study_from_dict(data, source="s.yaml")


# ------------------------------------------------------------------------ sampled columns
def test_scatter_columns_are_named_per_cylinder_and_have_the_given_moments():
    spec = scatter_spec()
    x = tolerance_inputs(spec, FakeEngineEvaluator())
    assert list(x.columns) == ([f"excitation.gain.{c}" for c in V12]
                               + [f"excitation.phase_deg.{c}" for c in V12])
    n = len(x)
    g = x.filter(like="excitation.gain.").to_numpy()
    p = x.filter(like="excitation.phase_deg.").to_numpy()
    # mean within 5 standard errors, sd within 5 standard errors of the sd (normal: sd/sqrt(2n))
    assert np.abs(g.mean(axis=0) - 1.0).max() < 5 * 0.04 / math.sqrt(n)
    assert np.abs(g.std(axis=0, ddof=1) - 0.04).max() < 5 * 0.04 / math.sqrt(2 * n)
    sd_u = 6.0 / math.sqrt(12)
    assert np.abs(p.mean(axis=0)).max() < 5 * sd_u / math.sqrt(n)
    assert p.min() >= -3.0 and p.max() <= 3.0
    # uniform on [-3, 3]: Kolmogorov-Smirnov of every phase column at the 1e-3 level
    assert min(st.kstest(p[:, j], st.uniform(-3, 6).cdf).pvalue for j in range(p.shape[1])) > 1e-3 / 12
    # one independent draw per cylinder: off-diagonal correlations ~ N(0, 1/n)
    r = np.corrcoef(np.hstack([g, p]).T)
    off = r[~np.eye(r.shape[0], dtype=bool)]
    assert np.abs(off).max() < 5 / math.sqrt(n)


def test_scatter_columns_join_lhs_and_sobol_sampling_with_the_named_parameters():
    n = 256
    for method in ("lhs", "sobol"):
        spec = scatter_spec(samples=n, method=method,
                            parameters={"K1.stiffness": {"dist": "normal", "rel_sd": 0.1}})
        x = tolerance_inputs(spec, FakeEngineEvaluator(names=("1", "2", "3")))
        assert list(x.columns) == ["K1.stiffness", "excitation.gain.1", "excitation.gain.2",
                                   "excitation.gain.3", "excitation.phase_deg.1",
                                   "excitation.phase_deg.2", "excitation.phase_deg.3"]
        u = np.column_stack([st.norm.cdf(x["K1.stiffness"], 2.0, 0.2)]
                            + [st.norm.cdf(x[f"excitation.gain.{c}"], 1.0, 0.04) for c in "123"]
                            + [(x[f"excitation.phase_deg.{c}"] + 3.0) / 6.0 for c in "123"])
        # both designs put exactly one point in each of the n equal strata of every column
        # (LHS by construction, scrambled Sobol' for n a power of two)
        strata = np.floor(u * n).astype(int)
        for j in range(u.shape[1]):
            assert sorted(strata[:, j]) == list(range(n)), (method, j)


def test_cylinder_names_from_the_evaluator():
    assert cylinder_names(FakeEngineEvaluator(names=("1A", "3B"))) == ("1A", "3B")

    class Counted:
        n_cylinders = 3
    assert cylinder_names(Counted()) == ("1", "2", "3")
    assert cylinder_names(object()) == ()


# --------------------------------------------------------------------------- Sobol' indices
J1, J2, F_HZ, T_HAT, LIMIT = 1.0, 2.0, 50.0, 1000.0, 5.0e4
JM = J1 * J2 / (J1 + J2)


class CylinderTrainEvaluator:
    """Two-inertia train; cylinders c1, c2 drive n0 and c3 drives n1 with T̂ g e^{iφ} at F_HZ."""

    cylinder_names = ("c1", "c2", "c3")
    nodes = ("n0", "n0", "n1")

    def __init__(self):
        from torsionlab.model import model_from_dict
        self.pt = model_from_dict({
            "name": "two inertias", "nodes": [{"name": "n0", "inertia": J1}, {"name": "n1", "inertia": J2}],
            "elements": [{"type": "shaft", "name": "K1", "from": "n0", "to": "n1", "stiffness": 1.0e5}]})

    def nominal(self, name):
        from torsionlab.studies import parameter_value
        return parameter_value(self.pt, name)

    def __call__(self, inputs):
        s = self.pt.for_gear(None)
        w = 2 * np.pi * F_HZ
        Z = s.dynamic_stiffness(np.array([w]))[0]
        z = s.element_complex_stiffness(np.array([w]))[0]
        i = s.element_index("K1")
        out = np.empty(len(inputs))
        for r in range(len(inputs)):
            f = np.zeros(Z.shape[0], dtype=complex)
            for c, node in zip(self.cylinder_names, self.nodes):
                g = inputs[f"excitation.gain.{c}"].iloc[r]
                ph = inputs[f"excitation.phase_deg.{c}"].iloc[r] if f"excitation.phase_deg.{c}" in inputs else 0.0
                f = f + T_HAT * g * np.exp(1j * np.deg2rad(ph)) * s.force_vector(node)
            q = np.linalg.solve(Z, f)
            out[r] = LIMIT / abs(z[i] * (s.B[i] @ q))
        return pd.DataFrame({"K1 torque": out, "worst": out})


def test_sobol_indices_of_cylinder_gains_match_the_closed_form_weights():
    """Undamped two-inertia train: the shaft torque is T̂ (w0 (g1 + g2) + w1 g3) with
    w0 = (Jm/J1) k/(k − Jm ω²) from a torque on n0 and w1 = −(Jm/J2) k/(k − Jm ω²) from n1,
    so for independent gains of equal spread S1 = ST = w_j² / (2 w0² + w1²) per cylinder
    and 1 for all gains together."""
    a = JM * (2 * math.pi * F_HZ) ** 2
    k = 1.0e5
    w0, w1 = JM / J1 * k / (k - a), -JM / J2 * k / (k - a)
    truth = np.array([w0 ** 2, w0 ** 2, w1 ** 2]) / (2 * w0 ** 2 + w1 ** 2)
    ev = CylinderTrainEvaluator()
    # the evaluator against the closed form at one sample
    one = pd.DataFrame({"excitation.gain.c1": [1.1], "excitation.gain.c2": [0.9], "excitation.gain.c3": [1.2]})
    assert (LIMIT / ev(one)["K1 torque"].iloc[0]) == pytest.approx(
        abs(T_HAT * (w0 * 2.0 + w1 * 1.2)), rel=1e-10)
    base = {"model": "m.yaml", "samples": 16, "seed": 3,
            "excitation_scatter": {"cylinder_gain": {"dist": "normal", "rel_sd": 0.05}}}
    spec = study_from_dict(dict(base, sensitivity={"samples": 1024, "bootstrap": 100, "seed": 4,
                                                   "excitation": "per_cylinder"}), source="s.yaml")
    res = run_study(spec, ev, progress=False)
    torque = LIMIT / res.sensitivity_margins["K1 torque"].to_numpy()  # linear in the gains
    idx = res.sobol_of(torque)
    assert list(idx["factor"]) == ["excitation.gain.c1", "excitation.gain.c2", "excitation.gain.c3"]
    for j in range(3):
        assert abs(idx["S1"][j] - truth[j]) < 4 * idx["S1_se"][j] + 2e-3, idx
        assert abs(idx["ST"][j] - truth[j]) < 4 * idx["ST_se"][j] + 2e-3, idx
    # grouped per kind (the default): one factor holding every gain explains everything
    spec = study_from_dict(dict(base, sensitivity={"samples": 256, "bootstrap": 50}), source="s.yaml")
    res = run_study(spec, ev, progress=False)
    idx = res.sobol_of(LIMIT / res.sensitivity_margins["K1 torque"].to_numpy())
    assert list(idx["factor"]) == ["excitation.gain"]
    for col in ("S1", "ST"):
        assert abs(idx[col][0] - 1.0) < 4 * idx[f"{col}_se"][0] + 2e-3, idx


def test_grouped_gain_index_of_a_linear_function_with_a_named_parameter():
    """y = 1 + Σ c_j g_j + b k: S(gains) = σ_g² Σ c_j² / V, S(k) = b² σ_k² / V, V their sum."""
    c = np.array([1.0, 2.0, 0.0])
    ev = FakeEngineEvaluator(names=("1", "2", "3"), weights=c, b=0.5)
    spec = study_from_dict({"model": "m.yaml", "samples": 8,
                            "parameters": {"K1.stiffness": {"dist": "normal", "rel_sd": 0.1}},
                            "excitation_scatter": {"cylinder_gain": {"dist": "normal", "rel_sd": 0.05},
                                                   "cylinder_phase_deg": {"dist": "normal", "sd": 2.0}},
                            "sensitivity": {"samples": 1024, "bootstrap": 100}}, source="s.yaml")
    res = run_study(spec, ev, progress=False)
    s = res.sobol["out"].set_index("factor")
    assert list(s.index) == ["K1.stiffness", "excitation.gain", "excitation.phase_deg"]
    vg, vk = 0.05 ** 2 * (c ** 2).sum(), 0.5 ** 2 * (0.1 * 2.0) ** 2
    for name, truth in (("K1.stiffness", vk / (vg + vk)), ("excitation.gain", vg / (vg + vk)),
                        ("excitation.phase_deg", 0.0)):
        for col in ("S1", "ST"):
            assert abs(s.loc[name, col] - truth) < 4 * s.loc[name, f"{col}_se"] + 2e-3, (name, col, s)


# ------------------------------------------------------------------------- bad study files
def test_bad_excitation_scatter_and_report_keys_give_one_line_and_exit_2(tmp_path, capsys):
    model = tmp_path / "two.yaml"
    model.write_text(yaml.safe_dump({
        "name": "two", "nodes": [{"name": "n0", "inertia": 1.0}, {"name": "n1", "inertia": 2.0}],
        "elements": [{"type": "shaft", "name": "K1", "from": "n0", "to": "n1", "stiffness": 1.0e5}]}))
    base = {"model": str(model), "samples": 20, "batch_size": 10,
            "parameters": {"K1.stiffness": {"dist": "normal", "rel_sd": 0.1}},
            "evaluate": {"kind": "harmonic_torque", "excite": "n0", "frequency_hz": 50.0,
                         "torque_amplitude": 1000.0, "limits": {"K1": 2000.0}}}
    f = tmp_path / "study.yaml"
    f.write_text(yaml.safe_dump(base))
    rc, out, err = run(["study", f, "--workers", "1", "--quiet", "--out", tmp_path / "ok"], capsys)
    assert rc == 0, err
    gain = {"dist": "normal", "rel_sd": 0.05}
    bad = [({"excitation_scatter": {"cylinder_gain": gain}}, "excitation_scatter: excitation scatter needs an engine"),
           ({"excitation_scatter": {"cylinder_gains": gain}}, "did you mean 'cylinder_gain'"),
           ({"excitation_scatter": {"source": "x"}}, "needs cylinder_gain and/or cylinder_phase_deg"),
           ({"excitation_scatter": {"cylinder_phase_deg": {"dist": "normal", "rel_sd": 0.1}}},
            "excitation_scatter.cylinder_phase_deg.rel_sd"),
           ({"excitation_scatter": {"cylinder_phase_deg": {"dist": "lognormal", "median": 1.0, "rel_sd": 0.1}}},
            "takes either sign"),
           ({"excitation_scatter": {"cylinder_gain": {"dist": "normal", "rel_sd": 0.3}}}, "must stay positive"),
           ({"excitation_scatter": {"cylinder_gain": {"dist": "uniform", "low": -0.1, "high": 1.1}}},
            "must stay positive"),
           ({"excitation_scatter": [1, 2]}, "excitation_scatter must be a mapping"),
           ({"sensitivity": {"samples": 8, "excitation": "each"}}, "sensitivity.excitation"),
           ({"report": {"samples": 0}}, "report.samples"),
           ({"report": {"smaples": 4}}, "did you mean 'samples'"),
           ({"report": {"sensitivity_samples": 4}}, "needs a sensitivity section"),
           ({"evaluate": {"kind": "assessment", "n_speeds": 3}}, "evaluate.n_speeds"),
           ({"evaluate": {"kind": "assessment", "kernel": "fortran"}}, "evaluate.kernel")]
    for change, needle in bad:
        d = dict(base)
        d.update(change)
        f.write_text(yaml.safe_dump(d))
        rc, out, err = run(["study", f, "--workers", "1", "--quiet", "--out", tmp_path / "b"], capsys)
        assert rc == 2, (change, err)
        assert len(err.strip().splitlines()) == 1 and needle in err and "study.yaml" in err, (needle, err)
        assert "Traceback" not in err


def test_assessment_speed_grid_reaches_the_evaluator():
    from torsionlab.studies.evaluators import evaluator_for
    spec = study_from_dict({"model": "m.yaml", "gear": "6", "evaluate": {"kind": "assessment", "n_speeds": 150},
                            "parameters": {"K7.static_stiffness": {"dist": "normal", "rel_sd": 0.1}}},
                           source="s.yaml")
    assert evaluator_for(spec).n_speeds == 150  # the model is loaded lazily: nothing read yet
    spec = study_from_dict({"model": "m.yaml", "gear": "6",
                            "parameters": {"K7.static_stiffness": {"dist": "normal", "rel_sd": 0.1}}},
                           source="s.yaml")
    from torsionlab.studies.assessment_evaluator import AssessmentEvaluator
    assert evaluator_for(spec).n_speeds == AssessmentEvaluator("m.yaml", "6").n_speeds  # its default
    assert evaluator_for(spec).kernel == "numpy"                                         # the reference


def test_assessment_kernel_reaches_the_evaluator():
    from torsionlab.assessment.sample_kernel import numba_available
    from torsionlab.errors import ModelError
    from torsionlab.studies.evaluators import evaluator_for
    spec = study_from_dict({"model": "m.yaml", "gear": "6", "evaluate": {"kind": "assessment", "kernel": "numba"},
                            "parameters": {"K7.static_stiffness": {"dist": "normal", "rel_sd": 0.1}}},
                           source="s.yaml")
    if numba_available():
        assert evaluator_for(spec).kernel == "numba"
    else:
        with pytest.raises(ModelError, match="needs numba"):
            evaluator_for(spec)


def test_scatter_alone_is_a_study_and_report_counts_default_to_the_file():
    spec = scatter_spec(samples=40)
    assert spec.names() == [] and spec.report_samples() == 40 and spec.report_sensitivity_samples() is None
    spec = scatter_spec(samples=40, sensitivity={"samples": 64}, report={"samples": 8, "sensitivity_samples": 4})
    assert (spec.report_samples(), spec.report_sensitivity_samples()) == (8, 4)
    with pytest.raises(ModelError, match="uncertain parameters, excitation scatter or a design"):
        study_from_dict({"model": "m.yaml"}, source="s.yaml")


# ------------------------------------------------------------------------- report module
def test_component_margins_take_the_smallest_quantity_per_component():
    m = pd.DataFrame({"K7 vibratory_torque": [0.5, 3.0, np.nan], "K7 damping_power": [2.0, 1.5, 4.0],
                      "J1 angle": [0.8, 0.7, 0.9]})
    m["worst"] = m.min(axis=1)
    gov, which = component_margins(m)
    assert gov["K7"].tolist() == [0.5, 1.5, 4.0]
    assert which["K7"].tolist() == ["vibratory_torque", "damping_power", "damping_power"]
    assert gov["worst"].tolist() == [0.5, 0.7, 0.9] and gov["J1"].tolist() == [0.8, 0.7, 0.9]


def test_tolerance_report_of_the_two_inertia_study_agrees_with_its_raw_margins(tmp_path):
    from test_studies import two_inertia_spec
    data = two_inertia_spec(tmp_path, samples=400, sensitivity={"samples": 32, "bootstrap": 20},
                            report={"samples": 100, "sensitivity_samples": 8})
    f = tmp_path / "study.yaml"
    f.write_text(yaml.safe_dump(data))
    rep = tolerance_report(f)
    assert rep.n_samples == 100 and rep.result.sensitivity_design.n == 8  # the report's counts
    rep2 = tolerance_report(f, n_samples=250)
    assert rep2.n_samples == 250
    raw = rep2.result.margins["K1 torque"].to_numpy()
    row = rep2.failure.set_index("component").loc["K1"]
    assert row["failures"] == int((raw < 1).sum()) and row["median"] == pytest.approx(np.median(raw))
    assert rep2.failure["component"].iloc[0] == "worst" and rep2.critical == "K1"
    facts = rep2.facts()
    assert facts["worst_p"] == pytest.approx((raw < 1).mean())
    assert facts["worst_p_lower"] <= facts["worst_p"] <= facts["worst_p_upper"]
    shown = failure_table(rep2)
    assert shown["failures"].iloc[1] == f"{int((raw < 1).sum())}/250"
    assert shown["P_f [%]"].iloc[1] == pytest.approx(100 * (raw < 1).mean())
    # the same rows as run_study on the same spec: the report adds no computation of its own
    direct = run_study(rep2.spec, __import__("torsionlab.studies.evaluators", fromlist=["x"]).evaluator_for(rep2.spec),
                       progress=False)
    assert np.array_equal(direct.margins["K1 torque"].to_numpy(), raw)


def test_assessment_evaluator_accepts_the_scatter_columns_when_it_reports_cylinders():
    """Integration with the assessment evaluator: nominal gains/phases change nothing, and a
    gas-torque phase shift of one full cycle (720 deg crank angle) common to every cylinder is
    the identity (order k = m/2 turns by k * 4 pi = 2 pi m), so every margin is unchanged. (A
    small common shift, e.g. 7 deg, is not an invariance: it moves the gas torque against the
    unshifted inertia torque of the reciprocating masses.)"""
    from pathlib import Path

    from torsionlab.studies.assessment_evaluator import AssessmentEvaluator
    model = Path(__file__).resolve().parents[1] / "data" / "paper_powertrain.yaml"
    ev = AssessmentEvaluator(str(model), "6", "full", n_speeds=120)
    names = cylinder_names(ev)
    if not names:
        pytest.skip("the assessment evaluator reports no cylinders (excitation scatter not wired in)")
    spec = study_from_dict({"model": str(model), "gear": "6", "samples": 2,
                            "excitation_scatter": {"cylinder_gain": {"dist": "normal", "rel_sd": 0.02},
                                                   "cylinder_phase_deg": {"dist": "normal", "sd": 1.0}}},
                           source="s.yaml")
    cols = list(tolerance_inputs(spec, ev).columns)
    assert len(cols) == 2 * len(names)
    ref = ev(pd.DataFrame({"K7.static_stiffness": [ev.nominal("K7.static_stiffness")]}))
    nominal = pd.DataFrame([[1.0] * len(names) + [0.0] * len(names)], columns=cols)
    cycle = pd.DataFrame([[1.0] * len(names) + [720.0] * len(names)], columns=cols)
    for x in (nominal, cycle):
        got = ev(x)
        np.testing.assert_allclose(got[ref.columns].to_numpy(), ref.to_numpy(), rtol=1e-9)
    small = ev(pd.DataFrame([[1.0] * len(names) + [7.0] * len(names)], columns=cols))
    assert not np.allclose(small[ref.columns].to_numpy(), ref.to_numpy(), rtol=1e-6)


def test_tolerance_notebook_declares_the_report_contract():
    """notebooks/70_tolerance.ipynb: the papermill parameters of the report contract, a default
    study whose report counts exist, and the self-checks in a remove-cell cell nbval compares."""
    from pathlib import Path

    import nbformat
    import papermill

    from torsionlab.studies import load_study
    root = Path(__file__).resolve().parents[1]
    nb_path = root / "notebooks" / "70_tolerance.ipynb"
    params = papermill.inspect_notebook(str(nb_path))
    assert {"model_path", "gear", "study_path", "n_samples", "out_dir"} <= set(params)
    assert {"model_file", "output_dir"} <= set(params)  # the pipeline's names, aliases of the above
    default = params["study_path"]["default"].strip("\"'")
    spec = load_study(root / default)
    assert spec.report_samples() < spec.samples and spec.report_sensitivity_samples() is not None
    nb = nbformat.read(nb_path, as_version=4)
    checks = [c for c in nb.cells if c.cell_type == "code" and "NBVAL_CHECK_OUTPUT" in c.source]
    assert checks and all("remove-cell" in c.metadata.get("tags", []) for c in checks)
    assert all(c.outputs for c in checks)  # executed: nbval has a reference to compare with
    # no study: the setup cell says so and every later cell is guarded by the study's result
    code = [c.source for c in nb.cells if c.cell_type == "code"
            and "parameters" not in c.metadata.get("tags", [])]
    assert "if study_path is None" in code[0]
    assert all(src.removeprefix("# NBVAL_CHECK_OUTPUT\n").startswith(("if rep is not None", "if rep is None"))
               for src in code[1:])
