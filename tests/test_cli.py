"""The CLI contracts of DESIGN.md: modes/frf output, and one-line errors with exit code 2."""
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from torsionlab.cli import main

from helpers import run, write

ROOT = Path(__file__).resolve().parents[1]




def design_chain(n=6, seed=0):
    """A chain written with only the DESIGN.md keys."""
    rng = np.random.default_rng(seed)
    J = rng.uniform(0.1, 3.0, n)
    k = rng.uniform(0.3e6, 6e6, n - 1)
    data = {"name": "design chain",
            "nodes": [{"name": f"n{i}", "inertia": float(J[i])} for i in range(n)],
            "elements": [{"type": "shaft", "name": f"K{i + 1}", "from": f"n{i}", "to": f"n{i + 1}",
                          "stiffness": float(k[i]), "damping": 15.0} for i in range(n - 1)]}
    return data, J, k


@pytest.mark.parametrize("fmt", ["m.yaml", "m.json"])
def test_modes_json_matches_scipy_eigh(tmp_path, capsys, fmt):
    data, J, k = design_chain(7, seed=1)
    p = write(tmp_path, data, fmt)
    rc, out, err = run(["modes", p, "--json"], capsys)
    assert rc == 0, err
    res = json.loads(out)
    K = np.zeros((7, 7))
    for i, kk in enumerate(k):
        K[i:i + 2, i:i + 2] += kk * np.array([[1, -1], [-1, 1]])
    lam = scipy.linalg.eigh(K, np.diag(J), eigvals_only=True)
    f_ref = np.sqrt(lam[1:]) / (2 * math.pi)
    np.testing.assert_allclose(res["natural_frequencies_hz"], f_ref, rtol=1e-9)
    assert res["rigid_body_modes"] == 1
    assert "natural_frequencies_self_consistent_hz" not in res
    shapes = np.array([[m[f"n{i}"] for i in range(7)] for m in res["mode_shapes"]])
    np.testing.assert_allclose(shapes @ np.diag(J) @ shapes.T, np.eye(6), atol=1e-10)


def test_modes_reports_self_consistent_with_a_coupling(tmp_path, capsys):
    p = write(tmp_path, {"nodes": [{"name": "fw", "inertia": 3.0}, {"name": "out", "inertia": 1.2}],
                         "elements": [{"type": "coupling", "name": "K7", "from": "fw", "to": "out",
                                       "static_stiffness": 2e6, "natural_frequency_hz": 25.0,
                                       "rated_torque": 8000}]})
    rc, out, _ = run(["modes", p, "--json"], capsys)
    res = json.loads(out)
    assert rc == 0
    assert res["natural_frequencies_hz"][0] == pytest.approx(math.sqrt(2e6 * (1 / 3 + 1 / 1.2)) / (2 * math.pi))
    assert res["natural_frequencies_self_consistent_hz"][0] > res["natural_frequencies_hz"][0]


def test_frf_csv_and_json(tmp_path, capsys):
    data, J, k = design_chain(3)
    p = write(tmp_path, data)
    rc, out, _ = run(["frf", p, "--excite", "n0", "--respond", "n2", "--f-min", 1, "--f-max", 100,
                      "--n", 11, "--csv"], capsys)
    assert rc == 0
    lines = out.strip().splitlines()
    assert lines[0] == "frequency_hz,magnitude_rad_per_Nm,phase_deg" and len(lines) == 12
    rc, out, _ = run(["frf", p, "--excite", "n0", "--respond", "n2", "--f-min", 1, "--f-max", 100,
                      "--n", 11, "--json"], capsys)
    res = json.loads(out)
    assert res["frequency_hz"][0] == pytest.approx(1.0) and res["frequency_hz"][-1] == pytest.approx(100.0)
    assert len(res["magnitude_rad_per_Nm"]) == 11 and len(res["phase_deg"]) == 11


def test_sweep_command(tmp_path, capsys):
    data, _, _ = design_chain(4)
    p = write(tmp_path, data)
    rc, out, _ = run(["sweep", p, "--element", "K2", "--k-min", 1e6, "--k-max", 4e6, "--n", 3, "--csv"], capsys)
    assert rc == 0
    assert out.splitlines()[0] == "gear,element,stiffness_Nm_per_rad,mode,frequency_hz"
    assert len(out.strip().splitlines()) == 1 + 3 * 3


BAD = [
    # (mutation, expected words in the message)
    (lambda d: d.pop("nodes"), ["nodes", "missing"]),
    (lambda d: d["elements"][0].pop("to"), ["elements[0]", "to", "missing"]),
    (lambda d: d["elements"][0].update(to="nx"), ["elements[0]", "unknown node", "nx"]),
    (lambda d: d["nodes"][1].update(damping=50), ["nodes[1]", "damping", "damper", "50"]),  # zero inertia is valid now (massless node)
    (lambda d: d["nodes"][1].update(inertia=-2.0), ["nodes[1]", "inertia", "-2.0"]),
    (lambda d: d["nodes"][1].update(inertia=float("nan")), ["nodes[1]", "inertia", "nan"]),
    (lambda d: d["nodes"][1].update(inertia="heavy"), ["nodes[1]", "inertia", "heavy"]),
    (lambda d: d["elements"][1].update(stiffness=0.0), ["elements[1]", "stiffness", "0.0"]),
    (lambda d: d["elements"][1].update(stiffness=-1e6), ["elements[1]", "stiffness", "-1000000.0"]),
    (lambda d: d["elements"][1].update(stiffness=float("nan")), ["elements[1]", "stiffness", "nan"]),
    (lambda d: d["elements"][1].update(name="K1"), ["elements[1]", "duplicate", "K1"]),
    (lambda d: d["nodes"][2].update(name="n1"), ["nodes[2]", "duplicate", "n1"]),
    (lambda d: d["nodes"].append({"name": "lonely", "inertia": 1.0}), ["lonely", "not connected"]),
    (lambda d: d["elements"][0].update(type="rubber"), ["elements[0]", "type", "rubber"]),
]


@pytest.mark.parametrize("mutate,words", BAD)
def test_bad_model_exit_2_one_line(tmp_path, capsys, mutate, words):
    data, _, _ = design_chain(4)
    mutate(data)
    p = write(tmp_path, data)
    rc, out, err = run(["modes", p], capsys)
    assert rc == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert str(p) in lines[0]
    for w in words:
        assert w in lines[0], (w, lines[0])


def geared(tmp_path):
    d = {"nodes": [{"name": "e", "inertia": 1.0}, {"name": "a", "inertia": 0.2}, {"name": "b", "inertia": 0.2},
                   {"name": "o", "inertia": 5.0}],
         "elements": [{"type": "shaft", "name": "K1", "from": "e", "to": "a", "stiffness": 1e6},
                      {"type": "clutch", "name": "C1", "from": "a", "to": "b"},
                      {"type": "shaft", "name": "K2", "from": "b", "to": "o", "stiffness": 1e6}],
         "roles": {"input": "e", "output": "o"},
         "gears": {"1": {"engaged": ["C1"], "ratio": 1.0}, "N": {"engaged": []}}}
    return d


def test_gear_errors(tmp_path, capsys):
    d = geared(tmp_path)
    d["gears"].pop("N")
    p = write(tmp_path, d)
    rc, _, err = run(["modes", p], capsys)
    assert rc == 2 and "give a gear" in err and "1" in err
    rc, _, err = run(["modes", p, "--gear", "7"], capsys)
    assert rc == 2 and "unknown gear" in err and "'7'" in err and "valid gears: 1" in err
    rc, out, _ = run(["modes", p, "--gear", "1", "--json"], capsys)
    assert rc == 0 and json.loads(out)["gear"] == "1"


def test_gear_whose_path_misses_the_output(tmp_path, capsys):
    p = write(tmp_path, geared(tmp_path))  # gear N engages nothing: the output is cut off
    rc, _, err = run(["modes", p, "--gear", "1"], capsys)
    assert rc == 2 and "gears.N" in err and "does not reach the output" in err


def test_ratio_mismatch_and_unknown_clutch(tmp_path, capsys):
    d = geared(tmp_path)
    d["gears"] = {"1": {"engaged": ["C1"], "ratio": 2.0}}
    rc, _, err = run(["modes", write(tmp_path, d)], capsys)
    assert rc == 2 and "gears.1.ratio" in err and "2.0" in err
    d["gears"] = {"1": {"engaged": ["CX"]}}
    rc, _, err = run(["modes", write(tmp_path, d)], capsys)
    assert rc == 2 and "gears.1.engaged" in err and "CX" in err


def test_malformed_yaml_and_missing_file(tmp_path, capsys):
    p = tmp_path / "bad.yaml"
    p.write_text("nodes: [ {name: a, inertia: 1}\nelements: :\n")
    rc, _, err = run(["modes", p], capsys)
    assert rc == 2 and "malformed YAML" in err and "bad.yaml" in err and len(err.strip().splitlines()) == 1
    rc, _, err = run(["modes", tmp_path / "nope.yaml"], capsys)
    assert rc == 2 and "nope.yaml" in err and "not found" in err


def test_bad_cli_arguments(tmp_path, capsys):
    data, _, _ = design_chain(3)
    p = write(tmp_path, data)
    with pytest.raises(SystemExit) as e:
        main(["frf", str(p), "--excite", "n0", "--respond", "n2", "--f-min", "-1", "--f-max", "10"])
    assert e.value.code == 2
    rc, _, err = run(["frf", p, "--excite", "n0", "--respond", "zz", "--f-min", 1, "--f-max", 10], capsys)
    assert rc == 2 and "unknown node" in err and "zz" in err
    rc, _, err = run(["frf", p, "--excite", "n0", "--respond", "n1", "--f-min", 10, "--f-max", 1], capsys)
    assert rc == 2 and "--f-max" in err


def test_installed_entry_point_no_traceback(tmp_path):
    exe = Path(sys.executable).with_name("torsionlab")
    data, _, _ = design_chain(3)
    data["nodes"][0]["inertia"] = -1
    p = write(tmp_path, data)
    r = subprocess.run([str(exe), "modes", str(p)], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr and "nodes[0]" in r.stderr
    r = subprocess.run([str(exe), "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "modes" in r.stdout and "frf" in r.stdout


def test_disconnected_train_is_an_error(tmp_path, capsys):
    data, _, _ = design_chain(5)
    data["elements"].pop(1)  # n1 and n2 no longer linked: two separate trains
    rc, _, err = run(["modes", write(tmp_path, data)], capsys)
    assert rc == 2 and "disconnected" in err and "n2" in err and len(err.strip().splitlines()) == 1


def test_transmits_checks_the_static_torque_flow(tmp_path, capsys):
    # a side branch hangs off the input: it idles, so it cannot be said to transmit
    d = geared(tmp_path)
    d["gears"] = {"1": {"engaged": ["C1"], "transmits": ["K1", "K2"]}}
    d["nodes"].append({"name": "side", "inertia": 0.5})
    d["elements"].append({"type": "shaft", "name": "KS", "from": "e", "to": "side", "stiffness": 1e6})
    rc, _, err = run(["modes", write(tmp_path, d), "--gear", "1"], capsys)
    assert rc == 0, err
    d["gears"]["1"]["transmits"] = ["K1", "KS"]
    rc, _, err = run(["modes", write(tmp_path, d), "--gear", "1"], capsys)
    assert rc == 2 and "gears.1.transmits" in err and "KS" in err and "no torque" in err


def test_static_torque_flow_through_a_gear_and_a_split():
    from torsionlab.assembly import static_torque_flow
    from torsionlab import model_from_dict
    # input e, two parallel shafts to m, rigid 1:3 pair to o: loads split by stiffness, output scaled by 3
    pt = model_from_dict({
        "nodes": [{"name": "e", "inertia": 1.0}, {"name": "m", "inertia": 0.1}, {"name": "g", "inertia": 0.1},
                  {"name": "o", "inertia": 2.0}],
        "elements": [{"type": "shaft", "name": "A", "from": "e", "to": "m", "stiffness": 1e6},
                     {"type": "shaft", "name": "B", "from": "e", "to": "m", "stiffness": 3e6},
                     {"type": "gear_pair", "name": "G", "from": "m", "to": "g", "ratio": 3.0},
                     {"type": "shaft", "name": "C", "from": "g", "to": "o", "stiffness": 1e6}]})
    s = pt.for_gear()
    loads = dict(zip(s.element_names, static_torque_flow(s, "e", "o")))
    assert loads["A"] == pytest.approx(0.25) and loads["B"] == pytest.approx(0.75)
    assert abs(loads["C"]) == pytest.approx(3.0)


def test_damper_needs_positive_damping(tmp_path, capsys):
    data, _, _ = design_chain(3)
    data["elements"].append({"type": "damper", "name": "D", "from": "n0", "to": "ground", "damping": 0.0})
    rc, _, err = run(["modes", write(tmp_path, data)], capsys)
    assert rc == 2 and "elements[2] (D).damping" in err


def test_tie_up_of_two_ratios_is_an_error(tmp_path, capsys):
    d = {"nodes": [{"name": "e", "inertia": 1.0}, {"name": "a", "inertia": 0.2}, {"name": "b", "inertia": 0.3},
                   {"name": "o", "inertia": 4.0}],
         "elements": [{"type": "shaft", "name": "K1", "from": "e", "to": "a", "stiffness": 1e6},
                      {"type": "clutch", "name": "C1", "from": "a", "to": "b"},
                      {"type": "gear_pair", "name": "G", "from": "a", "to": "b", "ratio": 2.0},
                      {"type": "shaft", "name": "K2", "from": "b", "to": "o", "stiffness": 5e5}],
         "gears": {"1": {"engaged": ["C1"]}, "2": {"engaged": []}}}
    rc, _, err = run(["modes", write(tmp_path, d), "--gear", "2"], capsys)
    assert rc == 2 and "gears.1.engaged" in err and "tie-up" in err and "C1" in err and "G" in err


def test_ratio_between_named_nodes(tmp_path, capsys):
    # e -K1- a =(1:1 clutch)= b -rigid 3:1- g -K2- o ; the ratio can be declared between a and g
    d = {"nodes": [{"name": "e", "inertia": 1.0}, {"name": "a", "inertia": 0.2}, {"name": "b", "inertia": 0.2},
                   {"name": "g", "inertia": 0.3}, {"name": "o", "inertia": 5.0}],
         "elements": [{"type": "shaft", "name": "K1", "from": "e", "to": "a", "stiffness": 1e6},
                      {"type": "clutch", "name": "C1", "from": "a", "to": "b"},
                      {"type": "gear_pair", "name": "G", "from": "b", "to": "g", "ratio": 3.0},
                      {"type": "shaft", "name": "K2", "from": "g", "to": "o", "stiffness": 1e6}],
         "roles": {"input": "e", "output": "o"},
         "gears": {"1": {"engaged": ["C1"], "ratio": 3.0, "ratio_between": ["a", "g"]}}}
    rc, _, err = run(["modes", write(tmp_path, d), "--gear", "1"], capsys)
    assert rc == 0, err
    d["gears"]["1"]["ratio"] = 2.0
    rc, _, err = run(["modes", write(tmp_path, d), "--gear", "1"], capsys)
    assert rc == 2 and "gears.1.ratio" in err and "3" in err
    d["gears"]["1"]["ratio_between"] = ["a", "nowhere"]
    rc, _, err = run(["modes", write(tmp_path, d), "--gear", "1"], capsys)
    assert rc == 2 and "ratio_between" in err and "nowhere" in err


def test_modes_cold_start_imports_neither_pandas_nor_the_assessment(tmp_path):
    """``torsionlab modes`` on a model with an ``assessment:`` section imports only what it uses.

    The section is validated through ``torsionlab.assessment.data``; the package's other
    modules (pandas, scipy.optimize, the forced-response solvers) stay unloaded: they were
    0.7 s of the CLI's 1.6 s cold start (issue 15 item 5). Checked in a fresh interpreter.
    """
    code = ("import sys; from torsionlab.cli import main; "
            "rc = main(['modes', 'data/paper_powertrain.yaml', '--gear', '6', '--json']); "
            "sys.stdout = sys.__stderr__; "
            "print(sorted(m for m in ('pandas', 'scipy.optimize', 'torsionlab.assessment.core', "
            "'torsionlab.forced') if m in sys.modules), rc)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert r.stderr.strip().splitlines()[-1] == "[] 0"
