"""The engineering assessment: every component × gear × load case against its permissible values.

For each gear the forced response (Eq. 7) to the engine orders is computed over the model's
speed range for every load case (:class:`~torsionlab.assessment.kernel.GearKernel` on the
gear's :class:`~torsionlab.assessment.response.GearEvaluator`: the modal base responses shared by
all load cases, a misfire as per-throw terms, every check as an array over cases × speeds), the
vibratory values are synthesised over the orders (sum of amplitudes by default), each check's
utilisation ``u(n) = value(n)/limit(n)`` is formed, the speed grid is refined adaptively around
every local peak of ``u`` near its maximum until the maximum changes by less than the
refinement tolerance, and the governing point (largest ``u``, i.e. smallest margin
``limit/|value|``; not always the largest value, since τ_C falls with speed) is reported.

Continuous limits exceeded in steady running (full, part and idle loads; misfire is an
emergency case and is not used to bar speeds) give barred speed ranges whose boundaries are
solved on ``u(n) − 1`` of the response curve (all brackets of a gear together by a vectorised
Illinois regula falsi, :func:`_solve_boundaries`, to 1e-7 r/min; the previous path,
``kernel=False``, by :func:`scipy.optimize.brentq`), with the transient allowance (τ_T for
shafts) evaluated inside each range.

Verdict: "fail" when any row that counts (every limit; torque-reversal flags only where a
rattle limit is declared) has a margin below 1. Duty-cycle damage: Miner's sum per shaft
(:func:`duty_damage`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from ..errors import DataError
from ..forced import _core
from ..forced.harmonic import synthesize as _synth_peak
from . import methods
from .data import Limits, load_limits, validate_section
from .kernel import GearKernel, ResponseCase
from .response import GearEvaluator

__all__ = ["assess", "AssessmentResult", "COLUMNS", "limits_for", "default_engine",
           "operating_range", "duty_damage", "shaft_limit_table"]

#: Columns of :attr:`AssessmentResult.components` (DESIGN.md first, then extras).
COLUMNS = ["name", "kind", "gear", "load_case", "quantity", "value", "limit", "unit", "margin",
           "speed_rpm", "order", "pass", "limit_kind", "counts_in_verdict", "margin_undefined_reason",
           "source"]
DEFAULT_ENGINE = "data/engine_v12.yaml"


def default_engine():
    """The repository's engine data (``data/engine_v12.yaml``)."""
    from ..excitation import load_engine
    from ..reporting import repo_path
    return load_engine(repo_path(DEFAULT_ENGINE))


def limits_for(powertrain, limits=None) -> Limits:
    """The limits to use: ``limits`` (a :class:`Limits` or a path), else the model's ``assessment:``."""
    if isinstance(limits, Limits):
        return limits
    if limits is not None:
        return load_limits(limits)
    sec = getattr(powertrain, "sections", None) or {}
    val = sec.get("assessment") if isinstance(sec, dict) else None
    if isinstance(val, Limits):
        return val
    raw = val if val is not None else powertrain.meta.get("assessment")
    if raw is None:
        raise DataError("the model names no permissible values: add a top-level 'assessment:' "
                        "(path of a limits file) or give --limits FILE", source=powertrain.source,
                        field="assessment")
    return validate_section(raw, powertrain.source, Path(powertrain.source).parent)


def operating_range(powertrain, engine) -> tuple:
    """The one speed range of every analysis [r/min]: ``Powertrain.operating_speed_rpm`` if the
    model gives it (contract 1), else the engine data's full-load curve."""
    r = getattr(powertrain, "operating_speed_rpm", None)
    if r is None:
        r = powertrain.meta.get("operating_speed_rpm")
    if r is not None:
        lo, hi = float(r[0]), float(r[1])
        if not (0 < lo < hi):
            raise DataError("operating speed range must be [min, max] with 0 < min < max",
                            source=powertrain.source, field="operating_speed_rpm", value=list(r))
        return lo, hi
    return float(engine.curve_speed_rpm[0]), float(engine.curve_speed_rpm[-1])


# ----------------------------------------------------------------------------- checks
@dataclass
class _Check:
    """One check: a quantity of one component, evaluated on a CaseResponse."""

    name: str
    kind: str
    quantity: str
    unit: str
    limit_kind: str          # continuous | transient | static
    counts: bool
    fn: object               # f(resp) -> (value (S,), limit (S,), order (S,))
    source: str = ""
    barring: bool = False    # exceedance defines barred speed ranges
    spec: tuple = ()         # the same check for the vectorised kernel (kernel.GearKernel)


def _synth(x, orders, synthesis):
    """Combine complex order amplitudes (S, O, L) over orders → (S, L)."""
    if synthesis == "peak":
        return _synth_peak(x, orders, "peak")
    return np.abs(x).sum(axis=1)


def _dominant(x, orders):
    return orders[np.argmax(np.abs(x), axis=1)]


class _Context:
    """Shared per-response computations (torque synthesis etc.) for the checks."""

    def __init__(self, resp, synthesis, flow):
        self.r = resp
        self.synthesis = synthesis
        self.flow = flow
        self._tv = None

    @property
    def torque(self):
        if self._tv is None:
            self._T = self.r.torque
            self._tv = _synth(self._T, self.r.orders, self.synthesis)     # (S, E)
        return self._tv

    def dominant(self, i):
        self.torque
        return _dominant(self._T[..., i], self.r.orders)

    def mean(self, i):
        return np.abs(self.flow[i] * self.r.arm[i] * self.r.mean_engine_torque)


def _build_checks(system, limits: Limits, rated_rpm: float):
    """The checks of one gear (components active in it)."""
    pt = system.powertrain
    names = system.element_names
    checks: list[_Check] = []

    def idx(n):
        return names.index(n) if n in names else None

    cpl = pt.roles.get("coupling")
    if cpl in limits.couplings and idx(cpl) is not None:
        i, L = idx(cpl), limits.couplings[cpl]
        src = L["source"]
        checks.append(_Check(cpl, "coupling", "mean_torque", "N*m", "static", True,
                             lambda c, i=i, L=L: (c.mean(i), np.full(c.r.speed_rpm.shape, L["T_KN"]),
                                                  np.full(c.r.speed_rpm.shape, np.nan)), src,
                             spec=("mean", i, float(L["T_KN"]))))
        checks.append(_Check(cpl, "coupling", "max_torque", "N*m", "transient", True,
                             lambda c, i=i, L=L: (c.mean(i) + c.torque[:, i],
                                                  np.full(c.r.speed_rpm.shape, L["T_Kmax"]), c.dominant(i)), src,
                             spec=("lin", i, 1.0, 1.0, 1.0, ("const", float(L["T_Kmax"])))))

        def vib(c, i=i, L=L):
            T = np.abs(c.r.torque[..., i])                                   # (S, O)
            f = c.r.omega / (2 * np.pi)
            lim = methods.coupling_permissible_vibratory_torque(L["T_KW"], f, L["frequency_reference_hz"],
                                                                L["frequency_exponent"])
            j = np.argmax(T / lim, axis=1)
            a = np.arange(T.shape[0])
            return T[a, j], lim[a, j], c.r.orders[j]
        checks.append(_Check(cpl, "coupling", "vibratory_torque", "N*m", "continuous", True, vib, src,
                             barring=True, spec=("cvib", i, float(L["T_KW"]), float(L["frequency_reference_hz"]),
                                                 float(L["frequency_exponent"]))))

        def pw(c, i=i, L=L):
            P = c.r.power[..., i]
            return P.sum(axis=1), np.full(P.shape[0], L["P_KV"] * L["temperature_factor"]), \
                c.r.orders[np.argmax(P, axis=1)]
        checks.append(_Check(cpl, "coupling", "damping_power", "W", "continuous", True, pw, src, barring=True,
                             spec=("power", i, float(L["P_KV"] * L["temperature_factor"]))))

    for n, S in limits.shafts.items():
        i = idx(n)
        if i is None:
            continue
        el = system.elements[i]
        wp = S["section_modulus"] or el.section_modulus
        if wp is None:
            raise DataError("no section modulus: give section_modulus in the limits file or diameters "
                            "in the model", source=limits.source, field=f"shafts.{n}.section_modulus",
                            value=None)
        d = el.meta.get("diameter_outer")
        d = float(d) if d is not None else (16.0 * wp / math.pi) ** (1.0 / 3.0)
        src = f"{methods.method_label(S)}; {S['source']}"

        try:                                   # a diameter outside a method's range (size factor)
            methods.permissible_stress(S, d, 1.0, 0.0)
        except ValueError as exc:
            raise DataError(str(exc), source=limits.source, field=f"shafts.{n}.size_factor",
                            value=round(d, 6)) from None

        def cont(c, i=i, wp=wp, S=S, d=d):
            tc, _ = methods.permissible_stress(S, d, c.r.speed_rpm / rated_rpm, c.mean(i) / wp)
            return c.torque[:, i] / wp, tc, c.dominant(i)

        def trans(c, i=i, wp=wp, S=S, d=d):
            _, tt = methods.permissible_stress(S, d, c.r.speed_rpm / rated_rpm, c.mean(i) / wp)
            return c.torque[:, i] / wp, tt, c.dominant(i)

        def peak(c, i=i, wp=wp, S=S):
            ty = S["material"].yield_strength / math.sqrt(3.0)
            return (c.mean(i) + c.torque[:, i]) / wp, np.full(c.r.speed_rpm.shape, ty), c.dominant(i)
        if S["method"] in methods.MEAN_STRESS_METHODS:
            # limits of the load case's nominal mean shear stress tau_m = |T_mean|/W_p (kernel: "mean_stress")
            def taum(tm, S=S, d=d):
                return methods.permissible_stress(S, d, 1.0, tm)
            lk = ("mean_stress", taum)
        else:
            def taus(s, S=S, d=d):
                return methods.permissible_stress(S, d, s / rated_rpm)
            lk = ("speed", taus)
        ty = S["material"].yield_strength / math.sqrt(3.0)
        checks.append(_Check(n, "shaft", "vibratory_stress", "Pa", "continuous", True, cont, src, barring=True,
                             spec=("lin", i, 1.0, 0.0, float(wp), lk + (0,))))
        checks.append(_Check(n, "shaft", "vibratory_stress_transient", "Pa", "transient", True, trans, src,
                             spec=("lin", i, 1.0, 0.0, float(wp), lk + (1,))))
        checks.append(_Check(n, "shaft", "max_stress", "Pa", "static", True, peak, src,
                             spec=("lin", i, 1.0, 1.0, float(wp), ("const", ty))))
        if S["spline"]:
            r = S["rattle_limit"]

            def rev(c, i=i, r=r):
                return c.torque[:, i], (r or 1.0) * c.mean(i), c.dominant(i)
            checks.append(_Check(n, "spline", "torque_reversal", "N*m", "continuous", r is not None, rev, src,
                                 spec=("lin", i, 1.0, 0.0, 1.0, ("mean", float(r or 1.0)))))

    engaged = set(system.gear.engaged) if system.gear else {e.name for e in system.constraints}
    for n, C in limits.clutches.items():
        if n not in engaged or idx(C["via_element"]) is None:
            continue
        i = idx(C["via_element"])

        def slip(c, i=i, C=C):
            return C["factor"] * (c.mean(i) + c.torque[:, i]), np.full(c.r.speed_rpm.shape, C["slip_torque"]), \
                c.dominant(i)
        checks.append(_Check(n, "clutch", "slip_torque", "N*m", "static", True, slip, C["source"],
                             spec=("lin", i, float(C["factor"]), float(C["factor"]), 1.0,
                                   ("const", float(C["slip_torque"])))))

    for n, Mx in limits.meshes.items():
        i = idx(n)
        if i is None:
            continue
        r = Mx["rattle_limit"]

        def rev(c, i=i, r=r):
            return c.torque[:, i], (r or 1.0) * c.mean(i), c.dominant(i)
        checks.append(_Check(n, "mesh", "torque_reversal", "N*m", "continuous", r is not None, rev, Mx["source"],
                             spec=("lin", i, 1.0, 0.0, 1.0, ("mean", float(r or 1.0)))))

    checked = [n for n in limits.nodes if n in system.node_names
               and (limits.nodes[n]["relative_to"] is None or limits.nodes[n]["relative_to"] in system.node_names)]
    node_list = list(dict.fromkeys(checked + [limits.nodes[n]["relative_to"] for n in checked
                                              if limits.nodes[n]["relative_to"] is not None]))
    for n in checked:
        A = limits.nodes[n]
        k = node_list.index(n)
        r = -1 if A["relative_to"] is None else node_list.index(A["relative_to"])

        def ang(c, k=k, r=r, A=A):
            x = c.r.angle[..., k] - (c.r.angle[..., r] if r >= 0 else 0.0)
            v = _synth(x[..., None], c.r.orders, c.synthesis)[:, 0]
            return v, np.full(v.shape, A["angle_limit"]), _dominant(x, c.r.orders)
        # an absolute free-end angle, or the twist of the node relative to its reference node
        checks.append(_Check(n, "node", "angle" if r < 0 else "relative_twist", "rad",
                             "continuous", True, ang, A["source"], barring=True,
                             spec=("angle", k, float(A["angle_limit"]), r)))

    for n, Dp in limits.dampers.items():
        i = idx(n)
        if i is None:
            continue

        def dpw(c, i=i, Dp=Dp):
            P = c.r.power[..., i]
            return P.sum(axis=1), np.full(P.shape[0], Dp["permissible_power"]), c.r.orders[np.argmax(P, axis=1)]
        checks.append(_Check(n, "damper", "damping_power", "W", "continuous", True, dpw, Dp["source"], barring=True,
                             spec=("power", i, float(Dp["permissible_power"]))))
    return checks, node_list


def shaft_limit_table(powertrain, gear, limits=None, engine=None, loads=(0.0, 1.0), speed_rpm=None):
    """Permissible shaft stresses of one gear: per shaft with a limit, its method (labelled), the
    section modulus, and τ_C, τ_T [Pa] at the nominal mean shear stress of each load fraction in
    ``loads`` at ``speed_rpm`` (default: the engine's rated speed; the mean torque of the engine
    data through the element, :func:`~torsionlab.assessment.response.mean_flow`).

    Returns
    -------
    pandas.DataFrame
        Columns ``shaft, method, W_p_m3, diameter_m`` and per load ``tau_m@L``, ``tau_C@L``,
        ``tau_T@L`` [Pa].
    """
    from .response import mean_flow
    lim = limits_for(powertrain, limits)
    eng = engine if engine is not None else default_engine()
    system = powertrain.for_gear(gear)
    names = system.element_names
    flow = mean_flow(system)
    n = float(speed_rpm if speed_rpm is not None else eng.rated_speed_rpm)
    rated = lim.rated_speed_rpm or eng.rated_speed_rpm
    rows = []
    for name, S in lim.shafts.items():
        if name not in names:
            continue
        i = names.index(name)
        el = system.elements[i]
        wp = S["section_modulus"] or el.section_modulus
        d = el.meta.get("diameter_outer")
        d = float(d) if d is not None else (16.0 * wp / math.pi) ** (1.0 / 3.0)
        row = {"shaft": name, "method": methods.method_label(S), "W_p_m3": wp, "diameter_m": d}
        for ld in loads:
            tm = abs(flow[i] * float(np.atleast_1d(eng.mean_torque(np.array([n]), float(ld)))[0])) / wp
            tc, tt = methods.permissible_stress(S, d, n / rated, tm)
            row.update({f"tau_m@{ld:g}": tm, f"tau_C@{ld:g}": float(np.ravel(tc)[0]),
                        f"tau_T@{ld:g}": float(np.ravel(tt)[0])})
        rows.append(row)
    return pd.DataFrame(rows)


def _evaluate(checks, ctx):
    """(value, limit, order) arrays (n_checks, S)."""
    v, l, o = [], [], []
    for ch in checks:
        a, b, c = ch.fn(ctx)
        v.append(np.asarray(a, float))
        l.append(np.asarray(b, float))
        o.append(np.asarray(c, float))
    return np.array(v), np.array(l), np.array(o)


def _util(v, l):
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(l > 0, np.abs(v) / np.where(l > 0, l, 1.0), np.where(np.abs(v) > 0, np.inf, 0.0))
    return u


def _refine(speeds, evalf, tol, frac, max_iter):
    """Adaptive refinement around the peaks of every check's utilisation.

    Returns the refined speeds and (value, limit, order, u) on them.
    """
    s = np.asarray(speeds, float)
    v, l, o = evalf(s)
    u = _util(v, l)
    prev = None
    for _ in range(int(max_iter)):
        new = []
        uf = np.where(np.isfinite(u), u, -1.0)
        umax = uf.max(axis=1) if u.size else np.array([])
        for c in range(u.shape[0]):
            uc = u[c]
            if not np.isfinite(umax[c]) or umax[c] <= 0:
                continue
            pk = np.flatnonzero((uc[1:-1] >= uc[:-2]) & (uc[1:-1] >= uc[2:]) & (uc[1:-1] >= frac * umax[c])) + 1
            for i in pk:
                new += [0.5 * (s[i - 1] + s[i]), 0.5 * (s[i] + s[i + 1])]
        cur = umax
        if prev is not None:
            ch = np.abs(cur - prev) / np.maximum(np.abs(cur), 1e-300)
            ch = ch[np.isfinite(ch)]
            if ch.size == 0 or ch.max() < tol:
                break
        prev = cur
        if not new:
            break
        new = np.setdiff1d(np.unique(np.round(new, 9)), s)
        if new.size == 0:
            break
        v2, l2, o2 = evalf(new)
        s = np.concatenate([s, new])
        order = np.argsort(s, kind="stable")
        s = s[order]
        v = np.concatenate([v, v2], axis=1)[:, order]
        l = np.concatenate([l, l2], axis=1)[:, order]
        o = np.concatenate([o, o2], axis=1)[:, order]
        u = _util(v, l)
    return s, v, l, o, u

def _response_case(case, engine) -> ResponseCase:
    """The kernel case of a load case (its load, its misfiring cylinder)."""
    dead = (engine.cylinder_index(case.misfire),) if case.misfire is not None else ()
    return ResponseCase(float(case.load), dead)


def _refine_sets(ker, grid, rcases, tol, frac, max_iter, cache=False, values=True):
    """:func:`_refine` for all cases of a gear at once: each case refined on its own speeds by the
    same rule (every local peak of every check's utilisation within ``frac`` of its maximum gets the
    two midpoints; a case stops when no maximum changes by ``tol`` or more), the modal base
    responses of each step computed once for the union of the cases' new speeds (``cache``: the
    kernel's store of shared products is kept across calls, as in a study). Without ``values``
    only the utilisations are kept (value and limit lists are None)."""
    C = len(rcases)
    s0 = np.asarray(grid, float)
    if cache:
        res = ker.evaluate_sets([s0] * C, rcases, cache=True)
        Vs = [r[0] for r in res]
        Ls = [r[1] for r in res]
    else:
        V, L, _ = ker.evaluate(s0, rcases)
        Vs = [V[c] for c in range(C)]
        Ls = [L[c] for c in range(C)]
    S = [s0.copy() for _ in range(C)]
    Us = [_util(Vs[c], Ls[c]) for c in range(C)]
    if not values:
        Vs = Ls = None
    prev = [None] * C
    active = list(range(C))
    for _ in range(int(max_iter)):
        todo, sets = [], []
        for c in active:
            s, u = S[c], Us[c]
            uf = np.where(np.isfinite(u), u, -1.0)
            umax = uf.max(axis=1) if u.size else np.array([])
            ok = np.isfinite(umax) & (umax > 0)
            with np.errstate(invalid="ignore"):
                m = ((u[:, 1:-1] >= u[:, :-2]) & (u[:, 1:-1] >= u[:, 2:])
                     & (u[:, 1:-1] >= frac * umax[:, None]) & ok[:, None])
            i = np.flatnonzero(m.any(axis=0)) + 1
            if prev[c] is not None:
                ch = np.abs(umax - prev[c]) / np.maximum(np.abs(umax), 1e-300)
                ch = ch[np.isfinite(ch)]
                if ch.size == 0 or ch.max() < tol:
                    continue
            prev[c] = umax
            if i.size == 0:
                continue
            new = np.concatenate([0.5 * (s[i - 1] + s[i]), 0.5 * (s[i] + s[i + 1])])
            new = np.setdiff1d(np.unique(np.round(new, 9)), s)
            if new.size == 0:
                continue
            todo.append(c)
            sets.append(new)
        active = todo
        if not todo:
            break
        res = ker.evaluate_sets(sets, [rcases[c] for c in todo], cache=cache)
        for c, new, (v2, l2, _) in zip(todo, sets, res):
            s = np.concatenate([S[c], new])
            order = np.argsort(s, kind="stable")
            S[c] = s[order]
            Us[c] = np.concatenate([Us[c], _util(v2, l2)], axis=1)[:, order]   # = _util of the merged
            if values:
                Vs[c] = np.concatenate([Vs[c], v2], axis=1)[:, order]
                Ls[c] = np.concatenate([Ls[c], l2], axis=1)[:, order]
    return S, Vs, Ls, Us


def _gear_cases(ev, ker, checks, cases, grid, synthesis, refine, refinement, engine):
    """Per load case of one gear: ``(speeds, value, limit, u, order at the governing point, evalf)``,
    ``evalf(speeds, only=None) -> (value, limit, order)`` for the barred-range boundaries."""
    out = []
    if ker is None:
        for case in cases:
            def evalf(s, case=case, only=None):
                r = ev.evaluate(s, case.load, case.misfire)
                sel = checks if only is None else [checks[i] for i in np.atleast_1d(only)]
                return _evaluate(sel, _Context(r, synthesis, ev.flow))
            if refine:
                s, v, l, o, u = _refine(grid, evalf, refinement["tolerance"],
                                        refinement["candidate_fraction"], refinement["max_iterations"])
            else:
                s = grid
                v, l, o = evalf(s)
                u = _util(v, l)
            j = np.argmax(np.where(np.isfinite(u), u, np.inf), axis=1)
            out.append((s, v, l, u, o[np.arange(len(checks)), j], evalf))
        return out
    rc = [_response_case(c, engine) for c in cases]
    if refine:
        S, V, L, U = _refine_sets(ker, grid, rc, refinement["tolerance"], refinement["candidate_fraction"],
                                  refinement["max_iterations"])
    else:
        v, l, _ = ker.evaluate(grid, rc)
        S = [np.asarray(grid, float)] * len(rc)
        V, L = list(v), list(l)
        U = [_util(a, b) for a, b in zip(V, L)]
    # dominant orders at the governing points only
    J = [np.argmax(np.where(np.isfinite(u), u, np.inf), axis=1) for u in U]
    sets = [np.unique(s[j]) for s, j in zip(S, J)]
    res = ker.evaluate_sets(sets, rc, orders=True)
    for c in range(len(rc)):
        s, j = S[c], J[c]
        og = res[c][2][np.arange(len(checks)), np.searchsorted(sets[c], s[j])]

        def evalf(x, c=c, only=None):
            v, l, _ = ker.evaluate(np.atleast_1d(np.asarray(x, float)), [rc[c]])
            sel = slice(None) if only is None else np.atleast_1d(only)
            return v[0][sel], l[0][sel], None
        out.append((s, V[c], L[c], U[c], og, evalf))
    return out


def _merge(intervals):
    out = []
    for a, b in sorted(intervals):
        if out and a <= out[-1][1] + 1e-9:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([a, b])
    return out


# ----------------------------------------------------------------------------- result
@dataclass
class AssessmentResult:
    """The assessment of a model (contract 5).

    Attributes
    ----------
    verdict : str
        ``"pass"`` or ``"fail"``.
    components : pandas.DataFrame
        One row per component × quantity × gear × load case at its governing point
        (columns :data:`COLUMNS`).
    barred_speed_ranges_rpm : dict
        gear -> list of ``[from, to]`` [r/min].
    barred_details : dict
        gear -> list of ``{from, to, components, transient_margin}``.
    damage : dict
        shaft -> Miner sum over the duty cycle (empty without a duty cycle).
    speed_range_rpm : tuple
    orders : ndarray
    limits_source : str
    notes : list of str
    barred_computed : bool
        Whether the barred speed ranges were computed (``assess(barred=False)``: not).
    """

    verdict: str
    components: pd.DataFrame
    barred_speed_ranges_rpm: dict
    barred_details: dict
    damage: dict
    speed_range_rpm: tuple
    orders: np.ndarray
    limits_source: str
    synthesis: str
    notes: list = field(default_factory=list)
    damage_detail: pd.DataFrame | None = None
    barred_computed: bool = True

    def governing(self, by=("gear", "load_case")) -> pd.DataFrame:
        """The governing row (smallest margin among rows that count) per ``by`` group."""
        df = self.components[self.components["counts_in_verdict"]].copy()
        df["_m"] = df["margin"].astype(float).fillna(np.inf)
        by = [by] if isinstance(by, str) else list(by)
        i = df.groupby(by, sort=False)["_m"].idxmin()
        return df.loc[i].drop(columns="_m").reset_index(drop=True)

    def summary_line(self) -> str:
        """One-line overall verdict."""
        df = self.components[self.components["counts_in_verdict"]]
        if df.empty:
            return "assessment: no checks"
        m = df["margin"].astype(float).fillna(np.inf)
        w = df.loc[m.idxmin()]
        nfail = int((~df["pass"].astype(bool)).sum())
        barred = sum(len(v) for v in self.barred_speed_ranges_rpm.values())
        return (f"{self.verdict.upper()}: {nfail} of {len(df)} checks fail; governing {w['name']} "
                f"({w['kind']}, {w['quantity']}) "
                + (f"in gear {w['gear']} {w['load_case']}" if w['gear'] else f"under {w['load_case']}")
                + f", margin {w['margin']:.3g} at {w['speed_rpm']:.0f} r/min order {w['order']:g}; "
                + (f"{barred} barred speed range(s)" if self.barred_computed
                   else "barred speed ranges not computed"))

    def to_json(self) -> dict:
        """JSON-ready dict (DESIGN.md keys; no NaN/Infinity: undefined values are ``None``)."""
        def clean(x):
            if isinstance(x, (float, np.floating)):
                return float(x) if math.isfinite(x) else None
            if isinstance(x, (np.integer,)):
                return int(x)
            if isinstance(x, (np.bool_,)):
                return bool(x)
            return x
        rows = [{k: clean(v) for k, v in r.items()} for r in self.components.to_dict(orient="records")]
        for r in rows:
            if r.get("margin_undefined_reason") in ("", None):
                r.pop("margin_undefined_reason", None)
        return {"verdict": self.verdict, "summary": self.summary_line(),
                "speed_range_rpm": [float(x) for x in self.speed_range_rpm],
                "orders": [float(k) for k in self.orders], "synthesis": self.synthesis,
                "limits": self.limits_source, "components": rows,
                "barred_speed_ranges_rpm": {g: [[float(a), float(b)] for a, b in v]
                                            for g, v in self.barred_speed_ranges_rpm.items()},
                "barred_speed_ranges": {g: [{k: clean(x) if not isinstance(x, list) else x
                                             for k, x in d.items()} for d in v]
                                        for g, v in self.barred_details.items()},
                "damage": {k: clean(v) for k, v in self.damage.items()},
                "notes": list(self.notes)}


# ----------------------------------------------------------------------------- assess
def assess(powertrain, gears=None, load_cases=None, limits=None, engine=None, n_speeds: int = 1000,
           speed_range_rpm=None, orders=None, refine: bool = True, coupling_stiffness=None,
           coupling_kappa=None, synthesis=None, damage: bool = True, method: str = "auto",
           powertrain_override=None, kernel: bool = True, workers=None,
           barred: bool = True) -> AssessmentResult:
    """Assess a power train against its permissible values (issue 10, contract 5).

    Parameters
    ----------
    powertrain : Powertrain
    gears : list of str, optional
        Gear ids (default: every gear; ``[None]`` for a model without a gear table).
    load_cases : list of str, optional
        Names among the limits file's load cases (default: all).
    limits : Limits or path, optional
        Default: the model's ``assessment:`` section.
    engine : Engine, optional
        Default: ``data/engine_v12.yaml``.
    n_speeds : int
        Points of the initial evenly spaced speed grid (then refined).
    speed_range_rpm : (float, float), optional
        Default: :func:`operating_range`.
    orders : array_like, optional
        Default: 0.5 … ``limits.max_order``.
    refine : bool
        Adaptive refinement around resonance peaks.
    coupling_stiffness, coupling_kappa : float, optional
        Coupling k_cs [N·m/rad] and damping factor κ instead of the model's (selection studies).
    synthesis : {"sum", "peak"}, optional
        Default from the limits file.
    damage : bool
        Compute the duty-cycle damage (needs the limits' duty cycle).
    kernel : bool
        Evaluate the checks with the vectorised :class:`~torsionlab.assessment.kernel.GearKernel`
        (default; the modal base responses of a gear shared by all its load cases, each case refined
        on its own speeds as before). ``False``: the previous path, one
        :meth:`GearEvaluator.evaluate` and one Python call per check for every case and every
        refinement step (the reference the kernel is tested against; same results to rounding).
    workers : int, optional
        Threads over the gears (default 1; 2 pays on an idle 2-core machine, on a loaded one
        the threads contend for the interpreter). The gears are independent, so the result does
        not depend on it.
    barred : bool
        Find the barred speed ranges (their boundaries solved, their components and transient
        margins). ``False``: not computed (``barred_speed_ranges_rpm`` and ``barred_details`` are
        empty, a note says so); every other result is the same (a catalogue ranking needs
        only the margins and the damage).

    Returns
    -------
    AssessmentResult
    """
    pt = powertrain
    lim = limits_for(pt, limits)
    eng = engine if engine is not None else default_engine()
    lim.check_model(pt)
    synthesis = synthesis or lim.synthesis
    if synthesis not in ("sum", "peak"):
        raise DataError("synthesis must be 'sum' or 'peak'", field="synthesis", value=synthesis)
    lo, hi = speed_range_rpm if speed_range_rpm is not None else operating_range(pt, eng)
    grid = _core.speed_grid(lo, hi, n_speeds)
    k = _core.order_list(orders, None if orders is not None else lim.max_order, eng)
    rated = lim.rated_speed_rpm or eng.rated_speed_rpm
    if gears is None:
        gears = pt.gear_ids or [None]
    cases = lim.expand_load_cases(load_cases, eng)

    def _gear(g):
        rows = []
        system = pt.for_gear(g)
        gid = system.gear.id if system.gear else ""
        checks, node_list = _build_checks(system, lim, rated)
        ev = GearEvaluator(system, eng, k, nodes=node_list, coupling_stiffness=coupling_stiffness,
                           coupling_kappa=coupling_kappa, method=method)
        ker = GearKernel(ev, checks, synthesis) if kernel else None
        intervals, dets = [], []
        per_case = _gear_cases(ev, ker, checks, cases, grid, synthesis, refine, lim.refinement, eng)
        bar = [c for c, ch in enumerate(checks) if ch.barring and ch.counts] if barred else []
        brackets, pending = [], []
        for ci, (case, (s, v, l, u, og, evalf)) in enumerate(zip(cases, per_case)):
            for c, ch in enumerate(checks):
                uc = u[c]
                j = int(np.argmax(np.where(np.isfinite(uc), uc, np.inf)))
                val, limv = float(abs(v[c, j])), float(l[c, j])
                reason = ""
                if val == 0.0:
                    margin = None
                    reason = "value is zero (the component carries no vibratory load here)"
                elif limv == 0.0:
                    margin = 0.0
                else:
                    margin = limv / val
                ok = margin is None or margin >= 1.0
                rows.append({"name": ch.name, "kind": ch.kind, "gear": gid, "load_case": case.name,
                             "quantity": ch.quantity, "value": val, "limit": limv, "unit": ch.unit,
                             "margin": margin, "speed_rpm": float(s[j]),
                             "order": float(og[c]) if np.isfinite(og[c]) else None, "pass": bool(ok),
                             "limit_kind": ch.limit_kind, "counts_in_verdict": bool(ch.counts),
                             "margin_undefined_reason": reason, "source": ch.source})
            if bar and case.kind != "misfire":
                env = u[bar].max(axis=0)                       # envelope of the continuous limits
                ex = env > 1.0
                if ex.any():
                    for a, b in _runs(ex):
                        left = right = None
                        if a > 0:
                            left = len(brackets)
                            brackets.append((ci, float(s[a - 1]), float(s[a])))
                        if b < s.size - 1:
                            right = len(brackets)
                            brackets.append((ci, float(s[b]), float(s[b + 1])))
                        pending.append((case, s, u, a, b, left, right))
        # the boundaries: where the envelope's utilisation crosses 1 between two grid speeds
        if ker is not None:
            roots = _solve_boundaries(ker, [_response_case(c, eng) for c in cases], bar, brackets)
        else:
            roots = []
            for ci, x0, x1 in brackets:
                def fenv(x, evalf=per_case[ci][5]):
                    vv, ll, _ = evalf(np.array([x]), only=bar)
                    return float(_util(vv, ll)[:, 0].max()) - 1.0
                roots.append(_boundary(fenv, np.array([x0, x1]), 0, 1))
        for case, s, u, a, b, left, right in pending:
            fa = roots[left] if left is not None else float(s[0])
            fb = roots[right] if right is not None else float(s[-1])
            intervals.append((fa, fb))
            for c in bar:
                if (u[c, a:b + 1] > 1.0).any():
                    dets.append((fa, fb, checks[c].name, checks[c].quantity, case.name))
        merged = _merge([list(x) for x in intervals])
        det = _barred_details(merged, dets, ev, checks, synthesis, cases, ker) if barred else []
        return gid, rows, merged, det, (ev, checks, ker)

    nw = _workers(workers, len(gears))
    from threadpoolctl import threadpool_limits
    # one BLAS thread: the kernel's products are small blocks (BLAS threads only spin on them)
    with threadpool_limits(1):
        if nw > 1:
            from concurrent.futures import ThreadPoolExecutor
            with ThreadPoolExecutor(nw) as pool:
                results = list(pool.map(_gear, gears))
        else:
            results = [_gear(g) for g in gears]
    rows, bars, details, notes, evaluators = [], {}, {}, [], {}
    for gid, r, merged, det, evs in results:
        rows += r
        if barred:
            bars[gid] = merged
            details[gid] = det
        evaluators[gid] = evs
    df = pd.DataFrame(rows, columns=COLUMNS)
    counted = df[df["counts_in_verdict"]]
    verdict = "pass" if bool(counted["pass"].all()) else "fail"
    dmg, ddet = {}, None
    if damage and lim.duty is not None:
        with threadpool_limits(1):
            dmg, ddet = duty_damage(pt, lim, eng, k, [g for g in gears], synthesis=synthesis,
                                    coupling_stiffness=coupling_stiffness, coupling_kappa=coupling_kappa,
                                    method=method, evaluators=evaluators)
    elif damage:
        notes.append("no duty cycle in the limits file: damage not computed")
    notes.append(f"vibratory values synthesised over orders by '{synthesis}'"
                 + (" (sum of amplitudes, an upper bound of the phase-correct peak)" if synthesis == "sum" else ""))
    if not barred:
        notes.append("barred speed ranges not computed (barred=False)")
    return AssessmentResult(verdict, df, bars, details, dmg, (lo, hi), k, lim.source, synthesis, notes, ddet,
                            barred_computed=bool(barred))


def _workers(workers, n_gears) -> int:
    if workers is None:
        workers = 1
    return max(1, min(int(workers), n_gears))


def _runs(mask):
    """Index runs [a, b] (inclusive) where mask is True."""
    idx = np.flatnonzero(mask)
    out = []
    start = prev = idx[0]
    for i in idx[1:]:
        if i != prev + 1:
            out.append((start, prev))
            start = i
        prev = i
    out.append((start, prev))
    return out


def _solve_boundaries(ker, rcases, bar, brackets, xtol=1e-7, max_iter=100):
    """Roots of ``f(x) = max_bar u(x) − 1`` in every bracket ``(case, x0, x1)`` at once.

    The vectorised counterpart of :func:`_boundary` (brentq): the Illinois variant of regula falsi
    with a bisection every third step, all brackets of a gear advanced together (one kernel call
    per step), until the bracket is narrower than ``xtol`` [r/min] (brentq's ``xtol`` is 1e-6).
    Without a sign change in a bracket the end point with the smaller |f| is returned, as
    :func:`_boundary` does.
    """
    if not brackets:
        return []
    cs = np.array([b[0] for b in brackets])
    a = np.array([b[1] for b in brackets], float)
    b = np.array([b[2] for b in brackets], float)

    def f(idx, x):
        out = np.empty(x.size)
        groups = {}
        for k, (i, xi) in enumerate(zip(cs[idx], x)):
            groups.setdefault(int(i), []).append(k)
        order = sorted(groups)
        sets = [x[groups[i]] for i in order]
        res = ker.evaluate_sets(sets, [rcases[i] for i in order])
        for i, (v, l, _) in zip(order, res):
            out[groups[i]] = _util(v[bar], l[bar]).max(axis=0) - 1.0
        return out

    n = a.size
    fab = f(np.concatenate([np.arange(n), np.arange(n)]), np.concatenate([a, b]))
    fa, fb = fab[:n], fab[n:]
    root = np.where(np.abs(fa) < np.abs(fb), a, b)
    root[fa == 0.0] = a[fa == 0.0]
    root[fb == 0.0] = b[fb == 0.0]
    act = (fa * fb < 0.0)
    side = np.zeros(n, int)
    for it in range(int(max_iter)):
        idx = np.flatnonzero(act)
        if not idx.size:
            break
        ai, bi, fai, fbi = a[idx], b[idx], fa[idx], fb[idx]
        x = (ai * fbi - bi * fai) / (fbi - fai)
        mid = 0.5 * (ai + bi)
        bis = ~((x > ai) & (x < bi)) | (it % 3 == 2)
        x = np.where(bis, mid, x)
        fx = f(idx, x)
        same_b = np.sign(fx) == np.sign(fbi)                               # x replaces b
        na, nb_, nfa, nfb = ai.copy(), bi.copy(), fai.copy(), fbi.copy()
        nb_[same_b], nfb[same_b] = x[same_b], fx[same_b]
        na[~same_b], nfa[~same_b] = x[~same_b], fx[~same_b]
        s_old = side[idx]
        nfa[same_b & (s_old == 1)] *= 0.5                                   # Illinois
        nfb[~same_b & (s_old == -1)] *= 0.5
        side[idx] = np.where(same_b, 1, -1)
        a[idx], b[idx], fa[idx], fb[idx] = na, nb_, nfa, nfb
        root[idx] = x
        done = (fx == 0.0) | (np.abs(nb_ - na) <= xtol)
        act[idx[done]] = False
    return [float(r) for r in root]


def _boundary(f, s, i0, i1):
    """Speed between s[i0] and s[i1] where ``f`` (utilisation − 1) changes sign (brentq)."""
    a, b = float(s[i0]), float(s[i1])
    fa, fb = f(a), f(b)
    if fa * fb > 0:
        return a if abs(fa) < abs(fb) else b
    return float(brentq(f, a, b, xtol=1e-6, rtol=1e-10))


def _barred_details(merged, dets, ev, checks, synthesis, cases, ker=None):
    """Per barred range: the components, and the transient allowance (smallest τ_T margin inside)."""
    out = []
    trans = [i for i, ch in enumerate(checks) if ch.limit_kind == "transient" and ch.kind == "shaft"]
    steady = [c for c in cases if c.kind != "misfire"]
    for a, b in merged:
        comps = sorted({f"{n} {q} ({lc})" for fa, fb, n, q, lc in dets if fa < b + 1e-9 and fb > a - 1e-9})
        tm = None
        if trans and b > a:
            s = np.linspace(a, b, 41)
            ms = []
            if ker is not None and steady:
                V, L, _ = ker.evaluate(s, [ResponseCase(float(c.load)) for c in steady])
                per = [(V[i][trans], L[i][trans]) for i in range(len(steady))]
            else:
                per = []
                for case in steady:
                    r = ev.evaluate(s, case.load)
                    v, l, _ = _evaluate([checks[i] for i in trans], _Context(r, synthesis, ev.flow))
                    per.append((v, l))
            for v, l in per:
                u = _util(v, l)
                if np.isfinite(u).any() and u.max() > 0:
                    ms.append(1.0 / u.max())
            tm = min(ms) if ms else None
        out.append({"from": float(a), "to": float(b), "components": comps, "transient_margin": tm})
    return out


# ----------------------------------------------------------------------------- damage
def duty_damage(powertrain, limits: Limits, engine, orders, gears, synthesis="sum", n_per_bin: int = 60,
                coupling_stiffness=None, coupling_kappa=None, method="auto", evaluators=None):
    """Miner's sum per shaft over the duty cycle.

    For each gear of the duty cycle (its share of the life), each speed bin and load of its
    histogram (time fraction), the local vibratory stress amplitude
    ``τ_a = β · τ_v`` (β the shaft's fatigue notch factor, τ_v the synthesised nominal stress)
    is evaluated on ``n_per_bin`` speeds evenly inside the bin (time spread evenly over the
    bin); the cycle rate is the frequency of the dominant order ``f = k n/60``; damage
    ``D = Σ t f / N(τ_a)`` with the material's Basquin curve (no damage below the endurance
    limit). With the material's ``sn_curve.mean_stress_correction: goodman`` the amplitude is
    first replaced by the fully reversed amplitude of equal damage on the Goodman line,
    ``τ_ar = τ_a/(1 − β τ_m/S_su)`` (:func:`methods.goodman_equivalent_amplitude`), ``τ_m`` the
    nominal mean shear stress of the bin's load (engine mean torque through the element / W_p),
    ``S_su = 0.577 S_ut``; a local mean stress at or above ``S_su`` gives infinite damage.
    Without it (``none``, the default) mean stress is ignored.

    Returns
    -------
    (dict shaft -> D, pandas.DataFrame per gear/shaft)
    """
    duty = limits.duty
    rated = limits.rated_speed_rpm or engine.rated_speed_rpm
    total: dict = {}
    det = []
    for g in gears:
        gid = "" if g is None else str(powertrain.gear(g).id if powertrain.gears else g)
        hours = duty.hours(gid)
        if hours <= 0 or gid not in duty.histograms:
            continue
        edges, loads, F = duty.histograms[gid]
        ker = None
        if evaluators and gid in evaluators:
            ev, checks, *rest = evaluators[gid]
            ker = rest[0] if rest else None
        else:
            system = powertrain.for_gear(g)
            checks, nodes = _build_checks(system, limits, rated)
            ev = GearEvaluator(system, engine, orders, nodes=nodes, coupling_stiffness=coupling_stiffness,
                               coupling_kappa=coupling_kappa, method=method)
            ker = GearKernel(ev, checks, synthesis)
        names = ev.system.element_names
        shafts = [(n, S) for n, S in limits.shafts.items() if n in names and S["material"].has_sn]
        if not shafts:
            continue
        nb = len(edges) - 1
        # speeds strictly inside each bin (midpoint rule)
        sub = np.concatenate([edges[b] + (np.arange(n_per_bin) + 0.5) / n_per_bin * (edges[b + 1] - edges[b])
                              for b in range(nb)])
        used = [j for j in range(len(loads)) if F[:, j].any()]
        idx = [names.index(n) for n, _ in shafts]
        if ker is not None and all(i in ker.pos for i in idx):
            Tv, Do = ker.torque_synthesis(sub, [ResponseCase(float(loads[j])) for j in used], idx)
        else:
            Tv, Do = [], []
            for j in used:
                ctx = _Context(ev.evaluate(sub, float(loads[j])), synthesis, ev.flow)
                Tv.append(ctx.torque[:, idx])
                Do.append(np.stack([ctx.dominant(i) for i in idx], axis=1))
        for q, j in enumerate(used):
            load = loads[j]
            for p, (n, S) in enumerate(shafts):
                i = idx[p]
                el = ev.system.elements[i]
                wp = S["section_modulus"] or el.section_modulus
                tau = S["stress_concentration"] * Tv[q][:, p] / wp
                f = Do[q][:, p] * sub / 60.0
                m = S["material"]
                if m.mean_stress_correction == "goodman":
                    tm = np.abs(np.atleast_1d(engine.mean_torque(sub, float(load)))
                                * ev.flow[i] * ev.arm[i]) / wp
                    tau = methods.goodman_equivalent_amplitude(
                        tau, S["stress_concentration"] * tm, 0.577 * m.tensile_strength)
                N = methods.basquin_cycles(tau, m.endurance_limit, m.knee_cycles, m.exponent)
                with np.errstate(divide="ignore"):                          # N = 0: static failure
                    rate = np.where(np.isfinite(N), f / np.where(np.isfinite(N), N, 1.0), 0.0)   # 1/s
                per_bin = rate.reshape(nb, n_per_bin).mean(axis=1)
                d = float(np.sum(per_bin * F[:, j]) * hours * 3600.0)
                total[n] = total.get(n, 0.0) + d
                det.append({"gear": gid, "shaft": n, "load": float(load), "hours": hours, "damage": d,
                            "max_local_stress_Pa": float(tau.max())})
    df = pd.DataFrame(det, columns=["gear", "shaft", "load", "hours", "damage", "max_local_stress_Pa"])
    return total, df
