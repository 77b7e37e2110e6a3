"""Study definitions as data: the study file (YAML), validated strictly.

A study file names the model, the gear(s) and load case, the uncertain
parameters with their distributions (:mod:`.distributions`), correlated
groups, optional engine-excitation scatter, the sample count, seed and batch
size, and optionally a design of experiments over design variables and a
Sobol' sensitivity analysis. Example (``data/studies/gear6_coupling_tolerance.yaml``)::

    name: gear-6 coupling tolerances
    model: ../paper_powertrain.yaml     # relative to this file
    gear: "6"
    load_case: full
    samples: 10000
    seed: 20261216
    batch_size: 500
    parameters:
      K7.static_stiffness: {dist: normal, rel_sd: 0.08, source: "catalogue ±15 % as ~2 sd"}
      K7.damping_factor:   {dist: uniform, rel_half_width: 0.2}
    correlations:
      - {parameters: [J7.inertia, J8.inertia], rho: 0.5}
    excitation_scatter:                 # per cylinder: excitation.gain.<cyl>, excitation.phase_deg.<cyl>
      cylinder_gain: {dist: normal, rel_sd: 0.03}
      cylinder_phase_deg: {dist: uniform, low: -2.0, high: 2.0}
    design:
      method: full_factorial
      variables:
        K7.static_stiffness: {levels: [1.0e6, 2.0e6, 4.0e6]}
    probability: 0.95
    sensitivity: {samples: 512}        # excitation: per_kind (default) | per_cylinder
    report: {samples: 64, sensitivity_samples: 8}   # counts of the report's tolerance section

Every key is known or the load fails naming file, field and value.
"""
from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ModelError
from .._validate import parse_number, read_mapping_file
from .distributions import check_distribution_keys, parse_distribution
from .sampling import METHODS, correlation_factor

__all__ = ["StudySpec", "DesignSpec", "load_study", "study_from_dict", "cylinder_names",
           "EXCITATION_PREFIX", "SCATTER_KINDS"]

_TOP = {"name", "description", "model", "gear", "gears", "load_case", "samples", "seed", "method",
        "batch_size", "confidence", "parameters", "correlations", "excitation_scatter", "design",
        "probability", "sensitivity", "evaluate", "report", "source", "sources"}
#: What a sample is evaluated by: the assessment (default) or one harmonic torque's element torques.
EVALUATE_KINDS = {
    "assessment": {"kind", "n_speeds", "kernel"},
    "harmonic_torque": {"kind", "excite", "frequency_hz", "torque_amplitude", "limits"},
}
_DESIGN = {"method", "samples", "variables", "seed"}
_SENS = {"samples", "method", "bootstrap", "seed", "excitation"}
_SCATTER = {"cylinder_gain", "cylinder_phase_deg", "source", "description"}
_REPORT = {"samples", "sensitivity_samples"}
#: How the excitation-scatter columns enter the Sobol' indices (``sensitivity.excitation``).
EXCITATION_FACTORS = ("per_kind", "per_cylinder")
#: Prefix of the per-sample excitation columns: ``excitation.gain.<cyl>``, ``excitation.phase_deg.<cyl>``.
EXCITATION_PREFIX = "excitation."
#: Study-file key → column kind of the excitation scatter, and the nominal value of each.
SCATTER_KINDS = {"cylinder_gain": ("gain", 1.0), "cylinder_phase_deg": ("phase_deg", 0.0)}
_CORR = {"parameters", "rho", "matrix", "source"}


def _unknown(keys, allowed, source, where):
    for k in keys:
        if k not in allowed:
            near = difflib.get_close_matches(str(k), sorted(allowed), n=1)
            hint = f"; did you mean '{near[0]}'?" if near else ""
            raise ModelError(f"unknown key{hint}", source=source,
                             field=f"{where}.{k}" if where else str(k), value=k)


@dataclass(frozen=True)
class DesignSpec:
    """A design of experiments over design variables.

    Attributes
    ----------
    method : str
        ``full_factorial``, ``lhs`` or ``sobol``.
    variables : dict
        name → ``{"levels": [...]}`` (full factorial) or ``{"low", "high"}``.
    samples : int
        Number of design points (lhs/sobol).
    seed : int
    """

    method: str
    variables: dict
    samples: int = 0
    seed: int = 0


@dataclass(frozen=True)
class StudySpec:
    """A validated study definition (see the module docstring).

    ``distributions`` are resolved against the model's nominal values by
    :meth:`resolve`; until then they are the raw mappings in ``parameters``.
    """

    name: str
    source: str
    model: Path | None
    gears: tuple
    load_case: str
    samples: int
    seed: int
    method: str
    batch_size: int
    confidence: float
    parameters: dict
    correlations: tuple = ()
    excitation_scatter: dict = field(default_factory=dict)
    design: DesignSpec | None = None
    probability: float = 0.95
    sensitivity: dict | None = None
    evaluate: dict = field(default_factory=lambda: {"kind": "assessment"})
    report: dict = field(default_factory=dict)
    raw: dict = field(default_factory=dict, compare=False)

    def names(self) -> list:
        """Named uncertain parameters, in file order (without the excitation-scatter columns)."""
        return list(self.parameters)

    def resolve(self, nominal) -> list:
        """Distributions of :meth:`names`, given ``nominal(name) -> float | None``."""
        out = []
        for n in self.names():
            try:
                value = nominal(n)
            except ModelError as exc:
                raise ModelError(f"the model has no such parameter ({exc.message})",
                                 source=self.source, field=f"parameters.{n}") from None
            out.append(parse_distribution(self.parameters[n], value, source=self.source,
                                          field=f"parameters.{n}"))
        return out

    # -------------------------------------------------------------- excitation scatter
    def scatter_distributions(self) -> dict:
        """Column kind (``gain``, ``phase_deg``) → the distribution every cylinder draws from."""
        out = {}
        for key, (kind, nominal) in SCATTER_KINDS.items():
            if key in self.excitation_scatter:
                out[kind] = parse_distribution(self.excitation_scatter[key], nominal,
                                               source=self.source,
                                               field=f"excitation_scatter.{key}")
        return out

    def scatter_columns(self, evaluator) -> list:
        """The per-sample excitation columns for ``evaluator``'s cylinders.

        ``excitation.gain.<cyl>`` for every cylinder (if ``cylinder_gain`` is
        given), then ``excitation.phase_deg.<cyl>`` for every cylinder (if
        ``cylinder_phase_deg`` is given), cylinders in the evaluator's order
        (:func:`cylinder_names`).

        Raises
        ------
        ModelError
            The study has excitation scatter and the evaluator has no cylinders.
        """
        if not self.excitation_scatter:
            return []
        cyl = cylinder_names(evaluator)
        if not cyl:
            raise ModelError("excitation scatter needs an engine (the evaluator has no cylinders)",
                             source=self.source, field="excitation_scatter",
                             value=type(evaluator).__name__)
        return [f"{EXCITATION_PREFIX}{kind}.{c}" for kind in self.scatter_distributions()
                for c in cyl]

    def tolerance_space(self, evaluator) -> tuple:
        """All uncertain columns and their distributions: the named parameters, then the scatter.

        Returns
        -------
        names : list of str
        distributions : list of Distribution
        """
        names = self.names()
        dists = self.resolve(evaluator.nominal) if names else []
        scatter = self.scatter_distributions()
        for col in self.scatter_columns(evaluator):
            names.append(col)
            dists.append(scatter[col[len(EXCITATION_PREFIX):].split(".", 1)[0]])
        return names, dists

    def groups(self) -> list:
        """Correlated groups as (column indices, Cholesky factor)."""
        names = self.names()
        out = []
        for i, (members, L) in enumerate(self.correlations):
            idx = []
            for m in members:
                if m not in names:
                    raise ModelError("a correlated parameter must be listed under parameters",
                                     source=self.source, field=f"correlations[{i}].parameters",
                                     value=m)
                idx.append(names.index(m))
            out.append((idx, L))
        return out

    def factors(self, columns=None) -> tuple:
        """Sensitivity factors: labels and column lists.

        Each correlated group is one factor (``a+b``); every other named
        parameter is one factor. Excitation-scatter columns (present in
        ``columns``, the full list of :meth:`tolerance_space`) are, with
        ``sensitivity.excitation: per_kind`` (default), one factor per kind —
        ``excitation.gain`` (the gains of all cylinders together) and
        ``excitation.phase_deg`` — and with ``per_cylinder`` one factor per column.
        """
        names = self.names()
        grouped, cols, labels = set(), [], []
        for idx, _ in self.groups():
            cols.append(idx)
            labels.append("+".join(names[i] for i in idx))
            grouped.update(idx)
        for i, n in enumerate(names):
            if i not in grouped:
                cols.append([i])
                labels.append(n)
        order = sorted(range(len(cols)), key=lambda g: min(cols[g]))
        labels, cols = [labels[g] for g in order], [cols[g] for g in order]
        extra = list(columns if columns is not None else [])[len(names):]
        per_kind = (self.sensitivity or {}).get("excitation", "per_kind") == "per_kind"
        kinds: dict = {}
        for j, col in enumerate(extra, start=len(names)):
            if per_kind:
                kinds.setdefault(col.rsplit(".", 1)[0], []).append(j)
            else:
                labels.append(col)
                cols.append([j])
        for label, idx in kinds.items():
            labels.append(label)
            cols.append(idx)
        return labels, cols

    # -------------------------------------------------------------- sample counts
    def report_samples(self) -> int:
        """Monte Carlo sample count of the report notebook (``report.samples``, else ``samples``)."""
        return int(self.report.get("samples", self.samples))

    def report_sensitivity_samples(self) -> int | None:
        """Saltelli base size N of the report (``report.sensitivity_samples``, else the file's)."""
        if not self.sensitivity:
            return None
        return int(self.report.get("sensitivity_samples", self.sensitivity["samples"]))


def cylinder_names(evaluator) -> tuple:
    """Cylinder names an evaluator reports (``cylinder_names``; else ``1 … n_cylinders``)."""
    names = getattr(evaluator, "cylinder_names", None)
    if names is not None:
        return tuple(str(c) for c in names)
    n = int(getattr(evaluator, "n_cylinders", 0) or 0)
    return tuple(str(i + 1) for i in range(n))


def _check_scatter(scatter, source) -> None:
    """Validate ``excitation_scatter`` (gain: nominal 1, positive; phase: absolute degrees)."""
    if not isinstance(scatter, dict):
        raise ModelError("excitation_scatter must be a mapping", source=source,
                         field="excitation_scatter", value=scatter)
    _unknown(scatter, _SCATTER, source, "excitation_scatter")
    if not any(k in scatter for k in SCATTER_KINDS):
        raise ModelError("excitation_scatter needs cylinder_gain and/or cylinder_phase_deg",
                         source=source, field="excitation_scatter", value=sorted(scatter))
    for key, (kind, nominal) in SCATTER_KINDS.items():
        if key not in scatter:
            continue
        where = f"excitation_scatter.{key}"
        d = scatter[key]
        check_distribution_keys(d, source=source, field=where)
        if kind == "phase_deg":
            if d["dist"] == "lognormal":
                raise ModelError("a phase shift takes either sign: use normal, truncnormal or "
                                 "uniform", source=source, field=f"{where}.dist", value=d["dist"])
            rel = sorted(k for k in d if str(k).startswith("rel_"))
            if rel:
                raise ModelError("a phase shift is absolute (degrees, nominal 0): give sd or "
                                 "low/high, not a relative spread", source=source,
                                 field=f"{where}.{rel[0]}", value=d[rel[0]])
        dist = parse_distribution(d, nominal, source=source, field=where)
        if kind == "gain":
            lowest = float(dist.ppf(np.finfo(float).eps))
            if not lowest > 0:
                raise ModelError(f"a cylinder gain must stay positive over the sampled range "
                                 f"(smallest draw {lowest:.3g}): use a smaller spread, truncnormal "
                                 f"with lower > 0 or lognormal", source=source, field=where,
                                 value=d)


def _int(data, key, source, *, default=None, lo=1):
    if key not in data:
        if default is None:
            raise ModelError("missing key", source=source, field=key)
        return default
    return int(parse_number(data[key], source=source, field=key, integer=True, lo=lo))


def study_from_dict(data: dict, source: str = "<study>", base_dir=None) -> StudySpec:
    """Validate a study mapping (see the module docstring)."""
    if not isinstance(data, dict):
        raise ModelError("a study must be a mapping", source=source, value=type(data).__name__)
    _unknown(data, _TOP, source, "")
    base = Path(base_dir) if base_dir is not None else Path(".")
    model = data.get("model")
    if model is not None and not isinstance(model, str):
        raise ModelError("model must be a file path", source=source, field="model", value=model)
    model_path = (base / model) if model else None
    if "gear" in data and "gears" in data:
        raise ModelError("give gear or gears, not both", source=source, field="gears")
    gears = data.get("gears", [data["gear"]] if "gear" in data else [])
    if not isinstance(gears, list):
        raise ModelError("gears must be a list", source=source, field="gears", value=gears)
    gears = tuple(str(g) for g in gears)
    load_case = str(data.get("load_case", "full"))
    method = str(data.get("method", "mc"))
    if method not in METHODS:
        raise ModelError(f"unknown sampling method; use one of {', '.join(METHODS)}",
                         source=source, field="method", value=method)
    params = data.get("parameters") or {}
    if not isinstance(params, dict):
        raise ModelError("parameters must be a mapping name -> distribution", source=source,
                         field="parameters", value=params)
    for n, d in params.items():
        if not isinstance(n, str) or "." not in n:
            raise ModelError("a parameter is named '<node or element>.<property>', e.g. "
                             "K7.static_stiffness", source=source, field="parameters", value=n)
        if not isinstance(d, dict) or "dist" not in d:
            raise ModelError("a parameter needs a distribution {dist: ...}", source=source,
                             field=f"parameters.{n}", value=d)
        # keys and numbers now; spreads and bounds when resolved against the nominal value
        check_distribution_keys(d, source=source, field=f"parameters.{n}")
    corr = []
    for i, c in enumerate(data.get("correlations") or []):
        where = f"correlations[{i}]"
        if not isinstance(c, dict):
            raise ModelError("a correlated group is a mapping {parameters: [...], rho: r}",
                             source=source, field=where, value=c)
        _unknown(c, _CORR, source, where)
        members = c.get("parameters")
        if not isinstance(members, list) or len(members) < 2 or len(set(members)) != len(members):
            raise ModelError("a correlated group lists two or more distinct parameters",
                             source=source, field=f"{where}.parameters", value=members)
        if ("rho" in c) == ("matrix" in c):
            raise ModelError("give rho (equicorrelation) or matrix", source=source, field=where)
        if "rho" in c:
            r = parse_number(c["rho"], source=source, field=f"{where}.rho", lo=-1.0, hi=1.0)
            m = len(members)
            R = [[1.0 if a == b else r for b in range(m)] for a in range(m)]
        else:
            R = c["matrix"]
        try:
            L = correlation_factor(R, source=source, field=f"{where}")
        except (TypeError, ValueError) as exc:
            raise ModelError(f"bad correlation matrix: {exc}", source=source, field=where) from None
        if L.shape[0] != len(members):
            raise ModelError("the matrix size must equal the number of parameters", source=source,
                             field=f"{where}.matrix", value=list(L.shape))
        corr.append((tuple(members), L))
    seen = set()
    for members, _ in corr:
        if seen & set(members):
            raise ModelError("a parameter may belong to one correlated group only", source=source,
                             field="correlations", value=sorted(seen & set(members)))
        seen |= set(members)
    scatter = data.get("excitation_scatter") or {}
    if scatter:
        _check_scatter(scatter, source)
    design = None
    if data.get("design") is not None:
        d = data["design"]
        if not isinstance(d, dict):
            raise ModelError("design must be a mapping", source=source, field="design", value=d)
        _unknown(d, _DESIGN, source, "design")
        dm = str(d.get("method", "full_factorial"))
        if dm not in ("full_factorial", "lhs", "sobol"):
            raise ModelError("design.method must be full_factorial, lhs or sobol", source=source,
                             field="design.method", value=dm)
        var = d.get("variables")
        if not isinstance(var, dict) or not var:
            raise ModelError("a design needs variables", source=source, field="design.variables",
                             value=var)
        for n, v in var.items():
            where = f"design.variables.{n}"
            if not isinstance(v, dict):
                raise ModelError("a design variable is {levels: [...]} or {low: a, high: b}",
                                 source=source, field=where, value=v)
            _unknown(v, {"levels", "low", "high", "source"}, source, where)
            if dm == "full_factorial":
                lv = v.get("levels")
                if not isinstance(lv, list) or not lv:
                    raise ModelError("a full-factorial variable needs levels", source=source,
                                     field=f"{where}.levels", value=lv)
                for j, x in enumerate(lv):
                    parse_number(x, source=source, field=f"{where}.levels[{j}]")
            else:
                for k in ("low", "high"):
                    if k not in v:
                        raise ModelError("an lhs/sobol variable needs low and high", source=source,
                                         field=f"{where}.{k}")
                lo = parse_number(v["low"], source=source, field=f"{where}.low")
                hi = parse_number(v["high"], source=source, field=f"{where}.high")
                if not hi > lo:
                    raise ModelError("high must exceed low", source=source, field=where,
                                     value=[lo, hi])
            if n in params:
                raise ModelError("a name is either a design variable or an uncertain parameter",
                                 source=source, field=where, value=n)
        ds = _int(d, "samples", source, default=0, lo=0)
        if dm != "full_factorial" and ds < 1:
            raise ModelError("an lhs/sobol design needs samples", source=source,
                             field="design.samples")
        design = DesignSpec(dm, dict(var), ds, _int(d, "seed", source, default=0, lo=0))
    sens = data.get("sensitivity")
    if sens is not None:
        if not isinstance(sens, dict):
            raise ModelError("sensitivity must be a mapping", source=source, field="sensitivity",
                             value=sens)
        _unknown(sens, _SENS, source, "sensitivity")
        sens = {"samples": _int(sens, "samples", source, default=256),
                "method": str(sens.get("method", "sobol")),
                "bootstrap": _int(sens, "bootstrap", source, default=200),
                "seed": _int(sens, "seed", source, default=0, lo=0),
                "excitation": str(sens.get("excitation", "per_kind"))}
        if sens["excitation"] not in EXCITATION_FACTORS:
            raise ModelError(f"sensitivity.excitation must be one of {', '.join(EXCITATION_FACTORS)}",
                             source=source, field="sensitivity.excitation", value=sens["excitation"])
        if sens["method"] not in METHODS:
            raise ModelError(f"unknown sampling method; use one of {', '.join(METHODS)}",
                             source=source, field="sensitivity.method", value=sens["method"])
    ev = data.get("evaluate", {"kind": "assessment"})
    if not isinstance(ev, dict) or ev.get("kind") not in EVALUATE_KINDS:
        raise ModelError(f"evaluate.kind must be one of {', '.join(EVALUATE_KINDS)}",
                         source=source, field="evaluate.kind",
                         value=ev.get("kind") if isinstance(ev, dict) else ev)
    _unknown(ev, EVALUATE_KINDS[ev["kind"]], source, "evaluate")
    if ev["kind"] == "harmonic_torque":
        for k in ("excite", "frequency_hz", "torque_amplitude", "limits"):
            if k not in ev:
                raise ModelError("missing key", source=source, field=f"evaluate.{k}")
        for k in ("frequency_hz", "torque_amplitude"):
            parse_number(ev[k], source=source, field=f"evaluate.{k}", positive=True)
        if not isinstance(ev["limits"], dict) or not ev["limits"]:
            raise ModelError("limits maps element names to permissible torque amplitudes [N m]",
                             source=source, field="evaluate.limits", value=ev["limits"])
        for k, v in ev["limits"].items():
            parse_number(v, source=source, field=f"evaluate.limits.{k}", positive=True)
    if ev["kind"] == "assessment" and "n_speeds" in ev:
        ev = dict(ev, n_speeds=int(parse_number(ev["n_speeds"], source=source,
                                                field="evaluate.n_speeds", integer=True, lo=10)))
    if ev["kind"] == "assessment" and "kernel" in ev:
        from ..assessment.sample_kernel import KERNELS
        if ev["kernel"] not in KERNELS:
            raise ModelError(f"evaluate.kernel must be one of {', '.join(KERNELS)}", source=source,
                             field="evaluate.kernel", value=ev["kernel"])
    report = data.get("report") or {}
    if not isinstance(report, dict):
        raise ModelError("report must be a mapping {samples: n, sensitivity_samples: m}",
                         source=source, field="report", value=report)
    _unknown(report, _REPORT, source, "report")
    report = {k: int(parse_number(report[k], source=source, field=f"report.{k}", integer=True,
                                  lo=1)) for k in report}
    if "sensitivity_samples" in report and sens is None:
        raise ModelError("report.sensitivity_samples needs a sensitivity section", source=source,
                         field="report.sensitivity_samples", value=report["sensitivity_samples"])
    if model_path is None:
        raise ModelError("missing key", source=source, field="model")
    if not params and design is None and not scatter:
        raise ModelError("a study needs uncertain parameters, excitation scatter or a design",
                         source=source,
                         field="parameters")
    return StudySpec(
        name=str(data.get("name", Path(source).stem)), source=source, model=model_path,
        gears=gears, load_case=load_case, samples=_int(data, "samples", source, default=1000),
        seed=_int(data, "seed", source, default=0, lo=0), method=method,
        batch_size=_int(data, "batch_size", source, default=500),
        confidence=parse_number(data.get("confidence", 0.95), source=source, field="confidence",
                                lo=0.5, hi=0.9999),
        parameters=dict(params), correlations=tuple(corr), excitation_scatter=dict(scatter),
        design=design,
        probability=parse_number(data.get("probability", 0.95), source=source,
                                 field="probability", lo=0.5, hi=0.99999),
        sensitivity=sens, evaluate=dict(ev), report=report, raw=dict(data))


def load_study(path) -> StudySpec:
    """Read and validate a study file (YAML or JSON)."""
    p = Path(path)
    data = read_mapping_file(p, what="study file")
    return study_from_dict(data, source=str(p), base_dir=p.parent)
