"""Issue 15, notebook 50's share: the fast paths give the results of the slow ones.

* ``read_bench_csv``: numpy's C reader (``_numbers_fast``) gives the array of the
  row-by-row ``float()`` reader bit for bit, and anything unusual falls back to it;
* ``identify_record``: the record read once, the harmonic-balance fit of its points done
  once when both extractions agree, and the same results as the separate calls otherwise;
* ``identify_series``: the columns without the HB cross-check are those of ``identify``;
* ``simulate_sweep``: the right-hand side on Python floats integrates to the same record
  as the float64 one (a reference copy of the previous right-hand side below).
"""
import copy
import csv
import math

import numpy as np
import pytest

from torsionlab.identification import pipeline
from torsionlab.identification.io import (RAW_COLUMNS, RawRecord, _numbers_by_row,
                                          _numbers_fast, read_bench_csv)
from torsionlab.reporting import repo_path


def _deep_equal(a, b, path="result"):
    """Equal dicts/lists/arrays/floats (NaN equal to NaN), with the path of a difference."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), (path, set(a) ^ set(b))
        for k in a:
            _deep_equal(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _deep_equal(x, y, f"{path}[{i}]")
    elif isinstance(a, np.ndarray):
        assert np.array_equal(a, b, equal_nan=True), path
    elif isinstance(a, float):
        assert a == b or (math.isnan(a) and math.isnan(b)), (path, a, b)
    else:
        assert a == b, (path, a, b)


def _by_row(path, n_cols):
    with open(path, newline="", encoding="utf-8-sig") as fh:
        reader = csv.reader(fh)
        next(reader)
        cols = RAW_COLUMNS if n_cols == 5 else ("frequency_hz", "amplitude_rad")
        return _numbers_by_row(reader, cols, str(path))


@pytest.mark.parametrize("path", sorted(repo_path("data/bench").glob("*.csv")),
                         ids=lambda p: p.name)
def test_fast_reader_equals_row_by_row_on_the_bench_files(path):
    n_cols = len(path.read_text().split("\n", 1)[0].split(","))
    fast = _numbers_fast(path, n_cols)
    assert fast is not None
    slow = _by_row(path, n_cols)
    assert fast.shape == slow.shape and np.array_equal(fast, slow)


def test_fast_reader_equals_row_by_row_on_unusual_but_valid_text(tmp_path):
    rng = np.random.default_rng(3)
    x = rng.standard_normal((40, 2)) * 10.0 ** rng.integers(-12, 12, (40, 2))
    cells = [[repr(float(v)), f"{w:.17e}"] for v, w in x]
    body = [f" {a} ,{b}  " for a, b in cells]          # spaces around the numbers
    body[5:5] = ["", "   "]                             # blank lines
    body.append("1e5,-0.0")
    for name, text in (("crlf", "a,b\r\n" + "\r\n".join(body) + "\r\n"),
                       ("bom", "\ufeffa,b\n" + "\n".join(body)),      # no final newline
                       ("one_row", "a,b\n3.25,7\n")):
        p = tmp_path / f"{name}.csv"
        p.write_bytes(text.encode("utf-8"))
        slow = _by_row(p, 2)
        fast = _numbers_fast(p, 2)
        if fast is not None:  # the C reader may decline a layout; never a different number
            assert fast.shape == slow.shape and np.array_equal(fast, slow), name
    assert _numbers_fast(tmp_path / "one_row.csv", 2) is not None


@pytest.mark.parametrize("text", ["a,b\n1,2\n3,nan\n", "a,b\n1,2\n3\n", "a,b\n1,2\n3,x\n",
                                  'a,b\n1,2\n"3",4\n', "a,b\n1,2\n,\n3,4\n", "a,b\n",
                                  "a,b\n1,2,\n", "a,b\n# 1,2\n3,4\n"])
def test_fast_reader_declines_what_the_row_reader_must_judge(tmp_path, text):
    p = tmp_path / "odd.csv"
    p.write_text(text)
    assert _numbers_fast(p, 2) is None


def test_fast_reader_keeps_the_named_errors(tmp_path):
    from torsionlab.errors import DataError
    p = tmp_path / "bad.csv"
    p.write_text("frequency_hz,amplitude_rad\n" + "\n".join(f"{f},{0.1 + f / 100}"
                                                            for f in range(1, 30))
                 + "\n31,abc\n")
    with pytest.raises(DataError, match=r"amplitude_rad: not a number on line 31 \(got .abc.\)"):
        read_bench_csv(p)


def _counting_identify_frf(monkeypatch):
    calls = []
    real = pipeline.identify_frf

    def counted(*a, **k):
        calls.append(1)
        return real(*a, **k)
    monkeypatch.setattr(pipeline, "identify_frf", counted)
    return calls


def test_identify_record_fits_the_points_once_with_the_results_of_separate_calls(monkeypatch):
    path = repo_path("data/bench/raw_stepped_down_T500.csv")
    frf0 = pipeline.to_frf(path)
    amp0 = pipeline.identify(frf0, inertia=28.0)
    eom0 = pipeline.identify(path, inertia=28.0)
    calls = _counting_identify_frf(monkeypatch)
    frf, amp, eom = pipeline.identify_record(path, inertia=28.0)
    assert len(calls) == 1  # every step steady: both extractions give the same points
    assert eom.data["steady_state"]["corrected"] == 0
    assert pipeline.same_points(frf, frf0)
    _deep_equal(amp.to_dict(), amp0.to_dict())
    _deep_equal(eom.to_dict(), eom0.to_dict())
    assert eom.to_dict()["amplitude_method"]["natural_frequency_hz"] == \
        amp.value("natural_frequency_hz")


def _short_dwell_record():
    """A stepped sweep whose dwell is 4 decay times: steps are transient-corrected."""
    from torsionlab.identification.bench import add_sensor_noise, simulate_sweep
    from torsionlab.identification.datasets import load_spec, rig_for, sweep_for
    spec = load_spec(repo_path("data/bench/datasets.json"))
    e = copy.deepcopy(next(x for x in spec["datasets"] if x["name"] == "raw_stepped_down_T500"))
    e["sweep"].update(settle_time_constants=2.0, n_coarse=8, n_fine=12)
    rig = rig_for(spec, e)
    rec = simulate_sweep(rig, sweep_for(rig, e["sweep"]), fs=e["fs_hz"], integrator="lsoda")
    rec = add_sensor_noise(rec, np.random.default_rng(7), 1e-6, 0.5)
    return RawRecord.from_dict(rec, source="short_dwell")


def test_identify_record_refits_when_the_extractions_differ(monkeypatch):
    rec = _short_dwell_record()
    amp0 = pipeline.identify(pipeline.to_frf(rec), inertia=28.0)
    eom0 = pipeline.identify(rec, inertia=28.0)
    calls = _counting_identify_frf(monkeypatch)
    frf, amp, eom = pipeline.identify_record(rec, inertia=28.0)
    assert eom.data["steady_state"]["corrected"] > 0
    assert len(calls) == 2  # the decay-aware points differ: fitted on their own
    _deep_equal(amp.to_dict(), amp0.to_dict())
    _deep_equal(eom.to_dict(), eom0.to_dict())
    assert eom.to_dict()["amplitude_method"]["natural_frequency_hz"] != \
        amp.value("natural_frequency_hz")


def test_series_columns_without_the_cross_check_equal_those_of_identify():
    paths = [repo_path(f"data/bench/raw_stepped_up_T{t}.csv") for t in (1000, 3000)]
    df, fit = pipeline.identify_series(paths, 28.0)
    for p, row in zip(paths, df.to_dict("records")):
        r = pipeline.identify(p, inertia=28.0)
        assert "natural_frequency_hz" in r.to_dict()["amplitude_method"]  # the full call fits
        assert row == {"file": str(p), "mean_torque_Nm": r.data["mean_torque_Nm"],
                       "mean_twist_rad": r.data["mean_twist_rad"],
                       "stiffness_Nm_per_rad": r.value("stiffness_Nm_per_rad"),
                       "stiffness_se": r.params["stiffness_Nm_per_rad"].stderr,
                       "natural_frequency_hz": r.value("natural_frequency_hz"),
                       "damping_ratio": r.value("damping_ratio")}
    lean = pipeline.identify_raw(read_bench_csv(paths[0]), 28.0, amplitude_fit=False)
    full = pipeline.identify(paths[0], inertia=28.0).to_dict()
    d = lean.to_dict()
    assert "skipped" in d.pop("amplitude_method")
    full.pop("amplitude_method")
    full.pop("checks", None)
    full.pop("paper_method", None)
    _deep_equal(d, full)


def _simulate_reference(rig, spec, fs, integrator, rtol=1e-8):
    """The previous integration loop of ``simulate_sweep`` (float64 right-hand side)."""
    from scipy.integrate import odeint, solve_ivp
    from torsionlab.identification.bench import _phase_law
    t_end, phase, freq, t_b = _phase_law(spec)
    t = np.arange(0.0, t_end, 1.0 / fs)
    J, c, Tm, Ta = rig.J1, rig.damping, rig.T_mean, rig.T_amp
    k1, k3 = rig.coupling.coupling.k_cs, rig.coupling.inv_q2 / 3.0
    d0 = rig.mean_twist
    scale = max(abs(d0), Ta / rig.tangent_stiffness)
    y = np.array([d0, 0.0])
    out = np.empty((len(t), 2))
    for a, b in zip(t_b[:-1], t_b[1:]):
        sel = (t >= a) & (t < b)
        ph_a = float(phase(np.array([a]))[0])
        f_a = float(freq(np.array([a]))[0])
        wmax = 2 * np.pi * max(f_a, rig.omega0 / (2 * np.pi))
        w_a = 2 * np.pi * f_a

        def rhs(tt, yy, a=a, ph_a=ph_a, w_a=w_a):
            d, v = yy
            s = tt - a
            T1 = Tm + Ta * math.sin(ph_a + w_a * s + 0.0 * s * s)
            return (v, (T1 - k1 * d - k3 * d * d * d - c * v) / J)
        atol = [1e-9 * scale, 1e-9 * scale * wmax]
        if integrator == "lsoda":
            sol = odeint(rhs, y, np.concatenate([[a], t[sel], [b]]), tfirst=True, rtol=rtol,
                         atol=atol, hmax=0.25 * 2 * np.pi / wmax)
            out[sel], y = sol[1:-1], sol[-1]
        else:
            sol = solve_ivp(rhs, (a, b), y, method="DOP853", t_eval=np.append(t[sel], b),
                            rtol=rtol, atol=atol, max_step=0.25 * 2 * np.pi / wmax)
            out[sel], y = sol.y[:, :-1].T, sol.y[:, -1]
    return out[:, 0]


@pytest.mark.parametrize("integrator", ["lsoda", "dop853"])
def test_bench_integration_unchanged(integrator):
    from torsionlab.identification.bench import simulate_sweep
    from torsionlab.identification.datasets import load_spec, rig_for, sweep_for
    spec = load_spec(repo_path("data/bench/datasets.json"))
    e = copy.deepcopy(next(x for x in spec["datasets"] if x["name"] == "raw_stepped_up_T500"))
    e["sweep"].update(n_coarse=4, n_fine=3)
    rig = rig_for(spec, e)
    sw = sweep_for(rig, e["sweep"])
    rec = simulate_sweep(rig, sw, fs=e["fs_hz"], integrator=integrator)
    assert np.array_equal(rec["theta1_rad"], _simulate_reference(rig, sw, e["fs_hz"], integrator))


def test_reuse_needs_the_same_inertia(monkeypatch):
    """A fit done with another inertia is not the cross-check of this one: fitted again."""
    rec = read_bench_csv(repo_path("data/bench/raw_stepped_down_T500.csv"))
    frf = pipeline.to_frf(rec)
    other = pipeline.identify_frf(frf, None)
    calls = _counting_identify_frf(monkeypatch)
    eom = pipeline.identify_raw(rec, 28.0, reuse=(frf, other))
    assert len(calls) == 1
    assert "stiffness_Nm_per_rad" in eom.to_dict()["amplitude_method"]  # fitted with J = 28
