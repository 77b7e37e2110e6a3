"""Coupling selection: catalogue ranking and the continuous optimum of k_cs and κ (issue 10, item 5).

* :func:`load_catalogue` — a catalogue of one coupling family (``data/couplings/*.yaml``);
* :func:`apply_candidate` — the model and limits with the coupling replaced by a catalogue size
  (stiffness ``k_cs = T_KN/twist``, damping factor κ, DIN 740-2 limits, driving/driven inertias);
* :func:`rank_catalogue` — every size assessed over gears and load cases, ranked by its worst
  margin, then by the duty-weighted damage (largest Miner sum); the governing component of each;
* :func:`engine_side` — the elements and nodes upstream of the model's coupling (what the coupling
  choice hardly changes), :func:`selection_settings` — the limits file's ``coupling_selection``
  block with these defaults;
* :func:`optimum_coupling` — the continuous k_cs (log-spaced scan, then a bounded refinement)
  and κ that maximise the smallest margin with the model's inertias and coupling limits, by the
  fast path (one :class:`~torsionlab.forced.fastpath.CouplingBasis` per gear; a new k_cs or κ
  costs a Sherman–Morrison update per speed and order).
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import minimize_scalar

from .._validate import parse_number, read_mapping_file
from ..errors import DataError, ModelError
from ..forced import _core
from ..model import GROUND
from .core import _build_checks, _util, assess, default_engine, limits_for, operating_range
from .kernel import GearKernel, ResponseCase
from .response import GearEvaluator

__all__ = ["load_catalogue", "apply_candidate", "rank_catalogue", "optimum_coupling", "margin_function",
           "engine_side", "selection_settings"]

_SIZE_KEYS = ("name", "T_KN", "twist_at_T_KN", "damping_factor", "T_Kmax", "T_KW", "P_KV", "J_driving",
              "J_driven", "source", "description")


def load_catalogue(path) -> dict:
    """Load and validate a coupling catalogue; returns ``{name, source, application, sizes}``."""
    p = Path(path)
    src = str(p)
    try:
        d = read_mapping_file(p, "coupling catalogue")
    except ModelError as exc:
        raise DataError(exc.message, source=exc.source, field=exc.field, value=exc.value) from None
    app = d.get("application")
    if not isinstance(app, dict) or "coupling" not in app:
        raise DataError("needs application.coupling (the element replaced)", source=src, field="application")
    sizes = d.get("sizes")
    if not isinstance(sizes, list) or not sizes:
        raise DataError("must be a non-empty list", source=src, field="sizes", value=sizes)
    out = []
    for i, s in enumerate(sizes):
        w = f"sizes[{i}]"
        if not isinstance(s, dict) or "name" not in s:
            raise DataError("each size needs a name", source=src, field=w, value=s)
        for k in s:
            if k not in _SIZE_KEYS:
                raise DataError(f"unknown key; known: {', '.join(_SIZE_KEYS)}", source=src, field=f"{w}.{k}", value=k)
        num = {}
        for k in _SIZE_KEYS[1:9]:
            try:
                num[k] = parse_number(s.get(k), source=src, field=f"{w}.{k}", positive=True)
            except ModelError as exc:
                raise DataError(exc.message, source=src, field=exc.field, value=exc.value) from None
        out.append({"name": str(s["name"]), **num, "k_cs": num["T_KN"] / num["twist_at_T_KN"],
                    "source": str(s.get("source", ""))})
    app = {"coupling": str(app["coupling"]), "driving_node": app.get("driving_node"),
           "driven_node": app.get("driven_node"),
           "driving_base_inertia": float(app.get("driving_base_inertia", 0.0)),
           "driven_base_inertia": float(app.get("driven_base_inertia", 0.0))}
    return {"name": str(d.get("name", p.stem)), "source": src, "application": app, "sizes": out}


def apply_candidate(powertrain, limits, size: dict, application: dict):
    """(powertrain, limits) with the coupling replaced by catalogue ``size``."""
    name = application["coupling"]
    e = powertrain.element(name)
    if e.coupling is None:
        raise ModelError("not a coupling", source=powertrain.source, field="application.coupling", value=name)
    cpl = replace(e.coupling, k_cs=size["k_cs"], kappa=size["damping_factor"], T_KN=size["T_KN"])
    new = replace(e, stiffness=size["k_cs"], coupling=cpl)
    pt = replace(powertrain, elements=tuple(new if x.name == name else x for x in powertrain.elements))
    if application.get("driving_node"):
        pt = pt.with_node_inertia(application["driving_node"],
                                  application["driving_base_inertia"] + size["J_driving"])
    if application.get("driven_node"):
        pt = pt.with_node_inertia(application["driven_node"],
                                  application["driven_base_inertia"] + size["J_driven"])
    old = limits.couplings.get(name, {})
    lim_c = {**old, "T_KN": size["T_KN"], "T_Kmax": size["T_Kmax"], "T_KW": size["T_KW"], "P_KV": size["P_KV"],
             "temperature_factor": old.get("temperature_factor", 1.0),
             "frequency_reference_hz": old.get("frequency_reference_hz", 10.0),
             "frequency_exponent": old.get("frequency_exponent", 0.5),
             "source": f"catalogue {size['name']}: {size['source']}"}
    return pt, replace(limits, couplings={**limits.couplings, name: lim_c})


def engine_side(powertrain) -> list[str]:
    """Names of the elements and nodes upstream of the model's coupling (the engine side).

    The connected part of the train that holds ``roles.input`` once the ``roles.coupling`` element
    is taken out: crank throws, crank sections, free-end damper, flywheel (ground attachments of
    those nodes included). A coupling choice changes their response little, so a catalogue ranking
    can show its worst margin with them left out (:func:`rank_catalogue`'s ``exclude``).

    Raises
    ------
    ModelError
        When the model's roles name no ``coupling`` or ``input``, or the coupling does not separate
        the input from the rest of the train.
    """
    roles = powertrain.roles or {}
    cpl, start = roles.get("coupling"), roles.get("input")
    if cpl is None or start is None:
        raise ModelError("the engine side needs the model's roles 'coupling' and 'input'",
                         source=powertrain.source, field="roles",
                         value="missing: " + ", ".join(k for k in ("coupling", "input") if roles.get(k) is None))
    elements = [e for e in powertrain.elements if not e.virtual and e.name != cpl]
    side, grew = {start}, True
    while grew:
        grew = False
        for e in elements:
            ends = [n for n in e.nodes if n != GROUND]
            if any(n in side for n in ends) and not all(n in side for n in ends):
                side.update(ends)
                grew = True
    other = [n for n in powertrain.element(cpl).nodes if n != GROUND and n not in side]
    if not other:
        raise ModelError("the coupling does not separate the engine side from the rest of the train",
                         source=powertrain.source, field="roles.coupling", value=cpl)
    names = [e.name for e in elements if all(n in side for n in e.nodes if n != GROUND)]
    return names + [n for n in powertrain.node_names if n in side]


def selection_settings(powertrain, limits=None) -> dict:
    """The coupling-selection study of a model: its limits file's ``coupling_selection`` block
    with the defaults filled in.

    Returns
    -------
    dict
        ``catalogue`` (Path or None: no catalogue ranking), ``gears`` (list of gear ids; every gear
        of the model by default, ``[None]`` for a model without a gear table), ``load_cases``
        (default ``full`` and ``idle`` where the limits file defines them), ``engine_side``
        (default :func:`engine_side`), ``source``, ``declared`` (the keys the file sets).
    """
    lim = limits_for(powertrain, limits)
    sel = dict(lim.selection or {})
    declared = sorted(k for k, v in sel.items() if v not in (None, ""))
    gears = sel.get("gears") or list(powertrain.gear_ids) or [None]
    cases = sel.get("load_cases") or [c for c in ("full", "idle") if c in lim.load_cases] or list(lim.load_cases)
    side = sel.get("engine_side")
    if side is None:
        try:
            side = engine_side(powertrain)
        except ModelError:
            side = []
    return {"catalogue": sel.get("catalogue"), "gears": gears, "load_cases": cases, "engine_side": side,
            "source": sel.get("source", ""), "declared": declared}


def rank_catalogue(powertrain, catalogue, limits=None, engine=None, gears=None, load_cases=None,
                   n_speeds: int = 400, include_model: bool = True, exclude=(), verdict_gears=None,
                   barred: bool = True, **kw) -> tuple:
    """Assess every catalogue size; rank by worst margin (descending), then by the largest damage.

    ``exclude``: component names (e.g. the engine side: crank sections, free end, damper, which the
    coupling choice hardly changes) left out of a second worst margin, ``worst_margin_excluding``,
    with its governing component, so the ranking can also show what the coupling itself decides.
    ``verdict_gears``: the gears whose checks decide ``verdict_selection`` (default: the gears
    assessed, ``gears``; the paper's selection is judged on gears 4–6).
    ``barred``: find each candidate's barred speed ranges (:func:`~.core.assess`); the ranking
    does not use them (``False``: the same table, the candidates' results without them).

    Returns
    -------
    (pandas.DataFrame, dict name -> AssessmentResult)
        Columns ``candidate, k_cs_Nm_per_rad, kappa, T_KN_Nm, worst_margin, governing_component,
        governing_kind, governing_quantity, governing_gear, governing_load_case, governing_speed_rpm,
        verdict, verdict_selection, max_damage, max_damage_shaft, rank`` (and with ``exclude``
        ``worst_margin_excluding, governing_excluding, verdict_selection_excluding``);
        ``verdict_selection`` is pass/fail over the ``verdict_gears``.
    """
    cat = load_catalogue(catalogue) if not isinstance(catalogue, dict) else catalogue
    lim = limits_for(powertrain, limits)
    eng = engine if engine is not None else default_engine()
    cands = []
    if include_model:
        e = powertrain.element(cat["application"]["coupling"])
        cands.append(("model " + e.name, powertrain, lim, e.coupling.k_cs, e.coupling.damping_factor,
                      lim.couplings[e.name]["T_KN"]))
    for s in cat["sizes"]:
        pt_c, lim_c = apply_candidate(powertrain, lim, s, cat["application"])
        cands.append((s["name"], pt_c, lim_c, s["k_cs"], s["damping_factor"], s["T_KN"]))
    vg = None if verdict_gears is None else [str(g) for g in verdict_gears]
    rows, results = [], {}
    for name, pt_c, lim_c, k, kap, tkn in cands:
        r = assess(pt_c, gears=gears, load_cases=load_cases, limits=lim_c, engine=eng, n_speeds=n_speeds,
                   barred=barred, **kw)
        results[name] = r
        df = r.components[r.components["counts_in_verdict"]]
        m = df["margin"].astype(float).fillna(np.inf)
        w = df.loc[m.idxmin()]
        g46 = df if vg is None else df[df["gear"].isin(vg)]
        dmg = max(r.damage.items(), key=lambda kv: kv[1]) if r.damage else (None, np.nan)
        rows.append({"candidate": name, "k_cs_Nm_per_rad": k, "kappa": kap, "T_KN_Nm": tkn,
                     "worst_margin": float(m.min()), "governing_component": w["name"],
                     "governing_kind": w["kind"], "governing_quantity": w["quantity"],
                     "governing_gear": w["gear"], "governing_load_case": w["load_case"],
                     "governing_speed_rpm": w["speed_rpm"], "verdict": r.verdict,
                     "verdict_selection": ("pass" if bool(g46["pass"].all()) else "fail") if len(g46) else None,
                     "max_damage": float(dmg[1]), "max_damage_shaft": dmg[0]})
        if exclude:
            rest = df[~df["name"].isin(list(exclude))]
            mr = rest["margin"].astype(float).fillna(np.inf)
            wr = rest.loc[mr.idxmin()] if len(rest) else None
            rows[-1].update({"worst_margin_excluding": float(mr.min()) if len(rest) else None,
                             "governing_excluding": None if wr is None else f"{wr['name']} {wr['quantity']}",
                             "verdict_selection_excluding": ("pass" if bool(
                                 (rest if vg is None else rest[rest["gear"].isin(vg)])["pass"].all()) else "fail")})
    out = pd.DataFrame(rows)
    out = out.sort_values(["worst_margin", "max_damage"], ascending=[False, True], ignore_index=True)
    out["rank"] = np.arange(1, len(out) + 1)
    return out, results


def margin_function(powertrain, limits=None, engine=None, gears=None, load_cases=("full", "idle"),
                    n_speeds: int = 300):
    """``f(k_cs, kappa) -> (smallest margin, governing (gear, case, component, quantity))`` by the fast path.

    The modal bases are built once per gear (:class:`~torsionlab.assessment.kernel.GearKernel`, all
    load cases of a gear in one evaluation); the model's inertias and coupling limits are kept; no
    refinement (a scan function; refine the answer with :func:`assess`).
    """
    lim = limits_for(powertrain, limits)
    eng = engine if engine is not None else default_engine()
    lo, hi = operating_range(powertrain, eng)
    grid = _core.speed_grid(lo, hi, n_speeds)
    k = _core.order_list(None, lim.max_order, eng)
    rated = lim.rated_speed_rpm or eng.rated_speed_rpm
    gears = gears or powertrain.gear_ids or [None]
    cases = lim.expand_load_cases(load_cases, eng)
    evs = []
    for g in gears:
        system = powertrain.for_gear(g)
        checks, nodes = _build_checks(system, lim, rated)
        checks = [c for c in checks if c.counts]
        ker = GearKernel(GearEvaluator(system, eng, k, nodes=nodes, method="fast"), checks, lim.synthesis)
        evs.append((system.gear.id if system.gear else "", ker, checks))

    def f(k_cs, kappa):
        best, where = np.inf, None
        for gid, ker, checks in evs:
            rc = [ResponseCase(case.load, (eng.cylinder_index(case.misfire),) if case.misfire else (),
                               float(k_cs), float(kappa)) for case in cases]
            V, L, _ = ker.evaluate(grid, rc)                 # all cases at once (the kernel, exact)
            for ci, case in enumerate(cases):
                u = _util(V[ci], L[ci])
                u = np.where(np.isfinite(u), u, 0.0)
                c, j = np.unravel_index(np.argmax(u), u.shape)
                if u[c, j] > 0 and 1.0 / u[c, j] < best:
                    best = 1.0 / u[c, j]
                    where = (gid, case.name, checks[c].name, checks[c].quantity, float(grid[j]))
        return best, where
    return f


def optimum_coupling(powertrain, limits=None, engine=None, gears=None, load_cases=("full", "idle"),
                     k_range=(3e4, 1e7), kappas=(0.05, 0.08, 0.10, 0.154, 0.2), n_k: int = 25,
                     n_speeds: int = 300) -> dict:
    """Continuous k_cs (and κ from ``kappas``) maximising the smallest margin (fast path).

    A log-spaced scan of ``n_k`` stiffnesses for each κ, then a bounded scalar refinement in
    log k_cs around the best scan point (Brent's method).

    Returns
    -------
    dict
        ``k_cs_Nm_per_rad, kappa, smallest_margin, governing`` (gear, load case, component,
        quantity, speed) and ``scan`` (DataFrame kappa, k_cs, smallest_margin, component).
    """
    f = margin_function(powertrain, limits, engine, gears, load_cases, n_speeds)
    ks = np.geomspace(k_range[0], k_range[1], n_k)
    rows = []
    for kap in kappas:
        for kk in ks:
            m, wh = f(kk, kap)
            rows.append({"kappa": kap, "k_cs_Nm_per_rad": kk, "smallest_margin": m,
                         "component": None if wh is None else f"{wh[2]} {wh[3]} (gear {wh[0]}, {wh[1]})"})
    scan = pd.DataFrame(rows)
    b = scan.loc[scan["smallest_margin"].idxmax()]
    kap = float(b["kappa"])
    i = int(np.argmin(np.abs(ks - b["k_cs_Nm_per_rad"])))
    a_, c_ = np.log(ks[max(i - 1, 0)]), np.log(ks[min(i + 1, ks.size - 1)])
    res = minimize_scalar(lambda x: -f(np.exp(x), kap)[0], bounds=(a_, c_), method="bounded",
                          options={"xatol": 1e-3})
    k_opt = float(np.exp(res.x))
    m_opt, where = f(k_opt, kap)
    if m_opt < b["smallest_margin"]:
        k_opt, (m_opt, where) = float(b["k_cs_Nm_per_rad"]), f(float(b["k_cs_Nm_per_rad"]), kap)
    return {"k_cs_Nm_per_rad": k_opt, "kappa": kap, "smallest_margin": float(m_opt), "governing": where,
            "scan": scan}
