"""Free vibration against closed forms, Holzer tables, referred equivalents and OpenTorsion."""
import math

import numpy as np
import pytest
import scipy.optimize

from torsionlab import model_from_dict, modes, natural_frequency_sweep, self_consistent_modes
from torsionlab.components import coupling_stiffness
from torsionlab.modal import batched_eigen

from helpers import chain, chain_dict, holzer_residual


def test_two_inertia_closed_form():
    J1, J2, k = 1.5, 0.7, 3.2e6
    res = modes(chain([J1, J2], [k]).for_gear())
    assert res.rigid_body_modes == 1
    assert res.omega[0] == pytest.approx(math.sqrt(k * (1 / J1 + 1 / J2)), rel=1e-12)
    # node-ratio of the mode: J1 theta1 = -J2 theta2 (momentum stays zero)
    th = res.shapes[:, 0]
    assert J1 * th[0] == pytest.approx(-J2 * th[1], rel=1e-10)


def test_three_inertia_closed_form():
    J1, J2, J3, k1, k2 = 1.2, 0.8, 2.5, 2.0e6, 1.0e6
    # characteristic polynomial of the free-free 3-inertia chain (lam = w^2, rigid root removed)
    a = J1 * J2 * J3
    b = -(k1 * J3 * (J1 + J2) + k2 * J1 * (J2 + J3))
    c = k1 * k2 * (J1 + J2 + J3)
    lam = np.sort(np.roots([a, b, c]).real)
    res = modes(chain([J1, J2, J3], [k1, k2]).for_gear())
    np.testing.assert_allclose(res.omega**2, lam, rtol=1e-12)


def test_holzer_residual_vanishes_at_every_frequency():
    rng = np.random.default_rng(3)
    J = rng.uniform(0.2, 3.0, 9)
    k = rng.uniform(0.5e6, 5e6, 8)
    res = modes(chain(J, k).for_gear())
    assert len(res.omega) == 8
    scale = np.sum(J) * res.omega**2  # torque scale of the table
    for w, s in zip(res.omega, scale):
        assert abs(holzer_residual(J, k, w)) < 1e-9 * s
    # and between two frequencies the residual is not small (the check has teeth)
    w_mid = 0.5 * (res.omega[2] + res.omega[3])
    assert abs(holzer_residual(J, k, w_mid)) > 1e-3 * np.sum(J) * w_mid**2


def test_modes_are_mass_normalised_and_orthogonal():
    J = [0.4, 1.1, 0.3, 2.0]
    res = modes(chain(J, [1e6, 2e6, 0.7e6]).for_gear())
    M = res.shapes.T @ np.diag(J) @ res.shapes
    np.testing.assert_allclose(M, np.eye(3), atol=1e-12)


def geared_model(internal=False, flexible=False, mesh_stiffness=1e9):
    J1, Jg1, Jg2, J3, k1, k2, z1, z2 = 2.0, 0.05, 0.12, 1.5, 1.5e6, 0.8e6, 26, 33
    gp = {"type": "gear_pair", "name": "G", "from": "g1", "to": "g2", "teeth_from": z1, "teeth_to": z2,
          "internal": internal}
    if flexible:
        gp.update(mesh_stiffness=mesh_stiffness, base_radius_from=0.026 * 2.2, base_radius_to=0.033 * 2.2)
    return model_from_dict({
        "nodes": [{"name": "a", "inertia": J1}, {"name": "g1", "inertia": Jg1},
                  {"name": "g2", "inertia": Jg2}, {"name": "b", "inertia": J3}],
        "elements": [{"type": "shaft", "name": "K1", "from": "a", "to": "g1", "stiffness": k1}, gp,
                     {"type": "shaft", "name": "K2", "from": "g2", "to": "b", "stiffness": k2}],
    }), (J1, Jg1, Jg2, J3, k1, k2, z2 / z1)


@pytest.mark.parametrize("internal", [False, True])
def test_geared_train_equals_hand_referred_chain(internal):
    pt, (J1, Jg1, Jg2, J3, k1, k2, i) = geared_model(internal)
    res = modes(pt.for_gear())
    # referred to the input side: inertia and stiffness behind the mesh divided by i^2
    ref = modes(chain([J1, Jg1 + Jg2 / i**2, J3 / i**2], [k1, k2 / i**2]).for_gear())
    np.testing.assert_allclose(res.omega, ref.omega, rtol=1e-12)
    # physical angle of a node behind the mesh: referred angle / i, sign of its rotation
    sign = 1.0 if internal else -1.0
    for m in range(2):
        th, tr = res.shapes[:, m], ref.shapes[:, m]
        s = np.sign(th[0] * tr[0])
        np.testing.assert_allclose(th[[0, 1]], s * tr[[0, 1]], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(th[2], s * sign * tr[1] / i, rtol=1e-9)
        np.testing.assert_allclose(th[3], s * sign * tr[2] / i, rtol=1e-9)


def test_flexible_mesh_converges_to_rigid_gear_pair():
    rigid, _ = geared_model()
    f_rigid = modes(rigid.for_gear()).frequencies_hz
    errs = []
    for k in (1e10, 1e12, 1e14):
        f_flex = modes(geared_model(flexible=True, mesh_stiffness=k)[0].for_gear()).frequencies_hz
        assert len(f_flex) == len(f_rigid) + 1  # one extra mode: the gears against the mesh
        errs.append(np.max(np.abs(f_flex[:2] / f_rigid - 1)))
    assert errs[0] > errs[1] > errs[2] and errs[2] < 1e-6


def test_engaged_clutch_is_the_limit_of_a_stiff_spring():
    base = chain_dict([1.0, 0.6, 0.4, 1.8], [2e6, 1e6, 1.5e6])
    clutch = dict(base, elements=base["elements"][:1] + [{"type": "clutch", "name": "C", "from": "n1", "to": "n2"}]
                  + base["elements"][2:])
    f_clutch = modes(model_from_dict(clutch).for_gear()).frequencies_hz
    errs = []
    for k in (1e8, 1e10, 1e12):
        spring = dict(base, elements=base["elements"][:1] + [{"type": "spring", "name": "C", "from": "n1",
                                                               "to": "n2", "stiffness": k}] + base["elements"][2:])
        f = modes(model_from_dict(spring).for_gear()).frequencies_hz[:2]
        errs.append(np.max(np.abs(f / f_clutch - 1)))
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 1e-6


def test_open_clutch_drops_the_cut_off_part():
    d = chain_dict([1.0, 0.6, 0.4, 1.8], [2e6, 1e6, 1.5e6])
    d["elements"][1] = {"type": "clutch", "name": "C", "from": "n1", "to": "n2", "engaged": False}
    s = model_from_dict(d).for_gear()
    assert s.node_names == ["n0", "n1"] and s.dropped_nodes == ["n2", "n3"]
    assert modes(s).omega[0] == pytest.approx(math.sqrt(2e6 * (1 / 1.0 + 1 / 0.6)))


def test_planetary_set_with_ring_held():
    # sun driven through K1, ring braked, carrier drives K2: ratio 1 + zr/zs
    zs, zr = 30, 78
    i = 1 + zr / zs
    pt = model_from_dict({
        "nodes": [{"name": "a", "inertia": 1.0}, {"name": "s", "inertia": 0.02}, {"name": "r", "inertia": 0.3},
                  {"name": "c", "inertia": 0.1}, {"name": "b", "inertia": 4.0}],
        "elements": [{"type": "shaft", "name": "K1", "from": "a", "to": "s", "stiffness": 1e6},
                     {"type": "planetary", "name": "P", "sun": "s", "ring": "r", "carrier": "c",
                      "teeth_sun": zs, "teeth_ring": zr},
                     {"type": "clutch", "name": "B", "from": "r", "to": "ground"},
                     {"type": "shaft", "name": "K2", "from": "c", "to": "b", "stiffness": 2e6}],
        "roles": {"input": "a", "output": "b"},
        "gears": {"1": {"engaged": ["B"], "ratio": i}},
    })
    res = modes(pt.for_gear("1"))
    ref = modes(chain([1.0, 0.02 + 0.1 / i**2, 4.0 / i**2], [1e6, 2e6 / i**2]).for_gear())
    np.testing.assert_allclose(res.omega, ref.omega, rtol=1e-12)
    sh = res.shape_table()
    assert sh.loc["r"].abs().max() < 1e-14  # the braked ring does not move
    np.testing.assert_allclose(sh.loc["c"], sh.loc["s"] / i, rtol=1e-10)


def test_grounded_train_has_no_rigid_body_mode():
    d = chain_dict([1.0, 2.0], [1e6])
    d["elements"].append({"type": "spring", "name": "S", "from": "n1", "to": "ground", "stiffness": 4e5})
    res = modes(model_from_dict(d).for_gear())
    assert res.rigid_body_modes == 0 and len(res.omega) == 2
    K = np.array([[1e6, -1e6], [-1e6, 1.4e6]])
    lam = np.sort(np.linalg.eigvals(np.linalg.solve(np.diag([1.0, 2.0]), K)).real)
    np.testing.assert_allclose(res.omega**2, lam, rtol=1e-12)


def test_torque_converter_splits_train_into_two_rigid_bodies():
    d = chain_dict([1.0, 0.5, 0.7, 3.0], [1e6, 1e6, 1e6])
    d["elements"][1] = {"type": "torque_converter", "name": "TC", "pump": "n1", "turbine": "n2", "damping": 200.0}
    res = modes(model_from_dict(d).for_gear())
    assert res.rigid_body_modes == 2
    expected = sorted([math.sqrt(1e6 * (1 / 1.0 + 1 / 0.5)), math.sqrt(1e6 * (1 / 0.7 + 1 / 3.0))])
    np.testing.assert_allclose(res.omega, expected, rtol=1e-12)


def coupling_model(k_cs=2e6, f_c0=25.0):
    return model_from_dict({
        "nodes": [{"name": "fw", "inertia": 3.0}, {"name": "out", "inertia": 1.2}],
        "elements": [{"type": "coupling", "name": "K7", "from": "fw", "to": "out", "static_stiffness": k_cs,
                      "natural_frequency_hz": f_c0, "rated_torque": 8000, "working_torque": 4000}],
    })


def test_self_consistent_frequency_solves_the_scalar_fixed_point():
    J1, J2, k_cs, f_c0 = 3.0, 1.2, 2e6, 25.0
    s = coupling_model(k_cs, f_c0).for_gear()
    w0 = 2 * math.pi * f_c0
    g = lambda w: w**2 - coupling_stiffness(w, k_cs, w0) * (1 / J1 + 1 / J2)
    w_ref = scipy.optimize.brentq(g, 1.0, 1e4, xtol=1e-12)
    sc = self_consistent_modes(s)
    assert sc.omega[0] == pytest.approx(w_ref, rel=1e-9)
    assert modes(s).omega[0] == pytest.approx(math.sqrt(k_cs * (1 / J1 + 1 / J2)), rel=1e-12)
    assert sc.omega[0] > modes(s).omega[0]


def test_sweep_matches_individual_solutions():
    pt = chain([1.0, 3.0, 0.5, 0.8], [2e6, 1e6, 3e6])
    vals = np.geomspace(0.5e6, 10e6, 7)
    df = natural_frequency_sweep(pt, [None], "K2", vals, n_modes=3)
    for v in vals:
        ref = modes(pt.with_element_stiffness("K2", v).for_gear()).frequencies_hz
        got = df[df.stiffness_Nm_per_rad == v].sort_values("mode").frequency_hz.to_numpy()
        np.testing.assert_allclose(got, ref, rtol=1e-10)


def test_batched_eigen_is_mass_orthonormal():
    s = chain([1.0, 3.0, 0.5], [2e6, 1e6]).for_gear()
    lam, phi = batched_eigen(s, np.array([[2e6, 1e6], [1e6, 4e6]]))
    for c in range(2):
        np.testing.assert_allclose(phi[c].T @ s.J @ phi[c], np.eye(3), atol=1e-12)
        np.testing.assert_allclose(phi[c].T @ s.K(stiffness=[[2e6, 1e6], [1e6, 4e6]][c]) @ phi[c],
                                   np.diag(lam[c]), atol=1e-6 * lam[c].max())


def test_energy_fractions_sum_to_one_and_match_kinetic_strain_balance():
    res = modes(chain([1.0, 3.0, 0.5, 0.8], [2e6, 1e6, 3e6]).for_gear())
    ke, se = res.kinetic_energy_fractions(), res.strain_energy_fractions()
    np.testing.assert_allclose(ke.sum(axis=0), 1.0)
    np.testing.assert_allclose(se.sum(axis=0), 1.0)
    # strain energy of a mass-normalised mode equals w^2 (= twice the kinetic energy amplitude)
    d = res.system.B @ res.shapes_dof
    np.testing.assert_allclose((res.element_stiffness.T * d**2).sum(axis=0), res.omega**2, rtol=1e-10)


def test_chain_matches_opentorsion():
    ot = pytest.importorskip("opentorsion")
    J = [0.3, 0.35, 0.33, 2.1, 0.9]
    k = [3.5e6, 4.0e6, 3.8e6, 2.5e6]
    disks = [ot.Disk(i, I=j) for i, j in enumerate(J)]
    shafts = [ot.Shaft(i, i + 1, L=None, idl=None, k=kk, I=0.0) for i, kk in enumerate(k)]
    asm = ot.Assembly(shafts, disk_elements=disks)
    lam, _ = asm.undamped_modal_analysis()
    w_ot = np.sort(np.abs(np.asarray(lam)))
    w_ot = w_ot[w_ot > 1e-3 * w_ot.max()]  # drop the rigid-body mode
    res = modes(chain(J, k).for_gear())
    # OpenTorsion returns omega (rad/s) or omega^2 depending on the call; compare either way
    if np.allclose(w_ot, res.omega**2, rtol=1e-6):
        w_ot = np.sqrt(w_ot)
    np.testing.assert_allclose(np.sort(w_ot), res.omega, rtol=1e-8)


def test_self_consistent_modes_are_distinct_ascending_fixed_points():
    # a chain with a coupling in the middle: every mode is a fixed point of its own index
    rng = np.random.default_rng(7)
    J = rng.uniform(0.1, 2.0, 12)
    d = chain_dict(J, rng.uniform(0.5e6, 5e6, 11))
    d["elements"][5] = {"type": "coupling", "name": "K6", "from": "n5", "to": "n6", "static_stiffness": 1e6,
                        "natural_frequency_hz": 40.0, "rated_torque": 8000, "working_torque": 3000}
    s = model_from_dict(d).for_gear()
    sc = self_consistent_modes(s)
    assert np.all(np.diff(sc.omega) > 0)
    assert np.all(sc.omega >= modes(s).omega - 1e-9)
    for i, w in enumerate(sc.omega):
        assert modes(s, omega=w).omega[i] == pytest.approx(w, rel=1e-8)
        # the returned shape is that train's i-th mode
        r = modes(s, omega=w)
        assert abs(r.shapes_dof[:, i] @ s.J @ sc.shapes_dof[:, i]) == pytest.approx(1.0, rel=1e-6)


def test_planetary_with_fixed_ring_member_on_ground_equals_braked_ring():
    zs, zr = 30, 78
    base = {"nodes": [{"name": "a", "inertia": 1.0}, {"name": "s", "inertia": 0.02},
                      {"name": "c", "inertia": 0.1}, {"name": "b", "inertia": 4.0}],
            "elements": [{"type": "shaft", "name": "K1", "from": "a", "to": "s", "stiffness": 1e6},
                         {"type": "planetary", "name": "P", "sun": "s", "ring": "ground", "carrier": "c",
                          "teeth_sun": zs, "teeth_ring": zr},
                         {"type": "shaft", "name": "K2", "from": "c", "to": "b", "stiffness": 2e6}]}
    i = 1 + zr / zs
    res = modes(model_from_dict(base).for_gear())
    ref = modes(chain([1.0, 0.02 + 0.1 / i**2, 4.0 / i**2], [1e6, 2e6 / i**2]).for_gear())
    np.testing.assert_allclose(res.omega, ref.omega, rtol=1e-12)


def test_damped_modes_of_a_two_inertia_train():
    J1, J2, k, c = 1.5, 0.7, 3.2e6, 400.0
    from torsionlab.modal import damped_modes
    d = damped_modes(chain([J1, J2], [k], [c]).for_gear())
    m = J1 * J2 / (J1 + J2)  # the relative coordinate is a SDOF oscillator of mass m
    wn = math.sqrt(k / m)
    assert len(d) == 1
    assert d.natural_frequency_hz[0] == pytest.approx(wn / (2 * math.pi), rel=1e-10)
    assert d.damping_ratio[0] == pytest.approx(c / (2 * math.sqrt(k * m)), rel=1e-10)


def test_damped_modes_need_a_freezing_frequency_with_a_coupling():
    from torsionlab.errors import TorsionlabError
    from torsionlab.modal import damped_modes
    s = coupling_model().for_gear()
    with pytest.raises(TorsionlabError, match="freeze"):
        damped_modes(s)
    d = damped_modes(s, frozen_at_hz=40.0)
    kc = s.elements[0].coupling
    w = 2 * math.pi * 40.0
    m = 3.0 * 1.2 / 4.2
    assert d.natural_frequency_hz[0] == pytest.approx(math.sqrt(kc.stiffness(w) / m) / (2 * math.pi), rel=1e-10)
    assert d.damping_ratio[0] == pytest.approx(kc.damping(w) / (2 * math.sqrt(kc.stiffness(w) * m)), rel=1e-10)


def test_nearest_damped_mode_picks_the_resonating_complex_mode():
    from torsionlab.modal import nearest_damped_mode
    s = chain([1.5, 0.7, 2.0], [3.2e6, 1.0e6], [400.0, 50.0]).for_gear()
    d = __import__("torsionlab.modal", fromlist=["damped_modes"]).damped_modes(s)
    nm = nearest_damped_mode(s, d.damped_frequency_hz[1] * 0.98)
    assert nm["mode"] == 2
    assert nm["natural_frequency_hz"] == pytest.approx(d.damped_frequency_hz[1])
    assert nm["damping_ratio"] == pytest.approx(d.damping_ratio[1])


def test_four_stroke_orders_never_exceed_max_order():
    from torsionlab.campbell import four_stroke_orders
    np.testing.assert_array_equal(four_stroke_orders(12.0), np.arange(1, 25) / 2)
    assert four_stroke_orders(12.3)[-1] == 12.0  # rounding 24.6 up would add order 12.5


def test_self_consistent_iteration_ends_at_the_rounding_level():
    """A tolerance below the eigen-solver's rounding still converges, to the same modes.

    A very soft mode next to stiff elements carries an absolute rounding error of about
    ε·λ_max/(2ω) in ω, which can exceed a relative ``tol``; the iteration must then stop
    once the steps no longer shrink (machine-independent: ``tol`` = 1e-17 is below ε).
    """
    s = model_from_dict({
        "nodes": [{"name": "a", "inertia": 2.0e2}, {"name": "b", "inertia": 0.02},
                  {"name": "c", "inertia": 3.0}, {"name": "d", "inertia": 1.4e2}],
        "elements": [
            {"type": "spring", "name": "S", "from": "a", "to": "b", "stiffness": 1.6e8},
            {"type": "spring", "name": "M", "from": "b", "to": "c", "stiffness": 6.0e7},
            {"type": "coupling", "name": "C", "from": "c", "to": "d", "static_stiffness": 2e6,
             "natural_frequency_hz": 66.0, "damping_factor": 0.08},
            {"type": "spring", "name": "W", "from": "d", "to": "ground", "stiffness": 1.1e3}],
    }).for_gear()
    ref = self_consistent_modes(s)                 # tol 1e-10
    tight = self_consistent_modes(s, tol=1e-17)    # below ε: ends by the rounding rule
    np.testing.assert_allclose(tight.omega, ref.omega, rtol=1e-9)
    # the fixed point holds, by a second eigen path (unbatched ``modes``), to the rounding
    # level ε·λ_max/(2ω²) relative (×10) that the soft mode's ω has at all
    lam_max = tight.omega.max() ** 2
    for i, w in enumerate(tight.omega):
        rel = max(1e-10, 10 * np.finfo(float).eps * lam_max / (2 * w ** 2))
        assert modes(s, element_stiffness=s.stiffness_values(w)).omega[i] == pytest.approx(w, rel=rel)
