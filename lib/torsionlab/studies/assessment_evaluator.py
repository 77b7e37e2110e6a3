"""Study evaluator on the engineering assessment: every component of one gear and load case.

Each sample is the assessment (:func:`torsionlab.assessment.assess`, same checks, same adaptive
refinement of the speed grid, same margins) of one gear and load case with the sampled
parameters. The margin of a component is the smallest margin (limit/|value|) over its counted
checks and the load case's concrete cases (``part`` = its three loads, ``misfire`` = every
cylinder); ``worst`` is the smallest over all components.

Parameters of a sample:

* the coupling's static stiffness (``<coupling>.static_stiffness`` or ``.stiffness``) and damping
  factor (``<coupling>.kappa``): the model and its modal base are kept; the coupling enters per
  sample by the exact Sherman–Morrison update of :class:`torsionlab.assessment.kernel.GearKernel`;
* per-cylinder excitation scatter (contract 2): ``excitation.gain.<cyl>`` (relative gain of the
  cylinder's gas torque, 1 nominal, 0 = no combustion, i.e. the misfire of that cylinder) and
  ``excitation.phase_deg.<cyl>`` (crank-angle shift of the cylinder's gas torque in degrees,
  positive = later, so order ``k`` is multiplied by ``e^{-ik ψ}``) for the cylinder names of the
  engine data (:attr:`AssessmentEvaluator.cylinder_names`). The throw torques are linear in the
  cylinder spectra, so a scattered sample is a per-sample weighted sum of per-throw base
  responses (no new base);
* anything else (inertias, other stiffnesses, Eq. 2's working torque) through
  :func:`~torsionlab.studies.evaluators.apply_parameters`: a new model and a new modal base per
  sample (correct, and much slower).

A batch of coupling samples (no cylinder changed: not the misfire case, no excitation scatter)
with the shared base is one vectorised evaluation by
:class:`torsionlab.assessment.sample_kernel.SampleKernel` (``fast=True``, the default): the
assessment's refinement rule on flat arrays over the batch, every (sample, speed) pair of the
initial grid and of each refinement step one item, the coupling by the Gram form of the exact
rank-1 update, and one store of base products per process kept across batches for the speeds
already met (the initial grid and the dyadic refinement points coincide between samples; the
store is bounded, :data:`~torsionlab.assessment.sample_kernel.STORE_BYTES`). ``fast=False`` runs
the reference path (:func:`torsionlab.assessment.core._refine_sets` on the kernel, the same
values to rounding; tested), which misfire and scatter cases and samples with their own base
always take (it is the faster there: per-throw terms, a base built per sample). ``kernel``
chooses the sample kernel's compiled form (``"numba"``, the optional ``fast`` extra; study files:
``evaluate: {kind: assessment, kernel: numba}``) or the numpy one (default, the reference); both
give the same refined speeds and margins equal to rounding (tested).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import ModelError
from .evaluators import apply_parameters, parameter_value

__all__ = ["AssessmentEvaluator", "EXCITATION_PREFIX"]

#: Prefix of the per-sample excitation columns (contract 2).
EXCITATION_PREFIX = "excitation."

#: Set-ups (kernel, store of base products) of this process by evaluator key: a pool worker
#: receives a pickled copy of the evaluator with every batch, and the copies share one set-up
#: instead of rebuilding the kernel and its store per batch. At most this many are kept.
_PROCESS_SETUPS: dict = {}
_MAX_SETUPS = 2


@dataclass
class AssessmentEvaluator:
    """Margins of every assessed component of one gear and load case per sample.

    Parameters
    ----------
    model : path
        Model file (with its ``assessment:`` limits).
    gear : str or None
    load_case : str
        A load case of the limits file (``full``, ``idle``, ``part``, ``misfire``, …).
    n_speeds : int
        Initial speed grid of each assessment (refined around resonances).
    fast : bool
        Batches through :class:`~torsionlab.assessment.sample_kernel.SampleKernel` (default);
        False: the reference path (``_refine_sets`` on the gear's kernel).
    kernel : str
        The sample kernel's Gram stage on the fast path: ``"numpy"`` (default, the reference) or
        ``"numba"`` (compiled, optional ``fast`` extra; equal to rounding, the same refinement).
    """

    model: str
    gear: str | None
    load_case: str = "full"
    n_speeds: int = 400
    fast: bool = True
    kernel: str = "numpy"
    _pt: object = field(default=None, init=False, repr=False, compare=False)
    _columns: list = field(default=None, init=False, repr=False, compare=False)
    _shared: object = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self):
        from ..assessment.sample_kernel import KERNELS, numba_available
        if self.kernel not in KERNELS:
            raise ValueError(f"kernel must be one of {KERNELS}, not {self.kernel!r}")
        if self.kernel == "numba" and not numba_available():
            raise ImportError("kernel='numba' needs numba: pip install -e '.[fast]'")

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_pt"] = None
        state["_shared"] = None        # rebuilt in the worker (modal base, kernel, stores)
        return state

    @property
    def powertrain(self):
        if self._pt is None:
            from ..model import load_model
            self._pt = load_model(Path(self.model))
        return self._pt

    @property
    def coupling(self):
        return self.powertrain.roles.get("coupling")

    @property
    def engine(self):
        return self._setup()["engine"]

    @property
    def cylinder_names(self) -> tuple:
        """Cylinder names of the engine data (the ``excitation.*.<cyl>`` columns)."""
        return tuple(str(c) for c in self.engine.cylinder_names)

    @property
    def n_cylinders(self) -> int:
        return len(self.cylinder_names)

    def nominal(self, name: str):
        if name.startswith(EXCITATION_PREFIX):
            kind = name[len(EXCITATION_PREFIX):].split(".", 1)[0]
            return {"gain": 1.0, "phase_deg": 0.0}.get(kind)
        obj, _, prop = name.rpartition(".")
        if obj == self.coupling and prop == "kappa":
            return None  # κ follows Eq. 2 per speed: a κ distribution is given in absolute terms
        return parameter_value(self.powertrain, name)

    # ------------------------------------------------------------------ set-up
    def _key(self):
        """What the set-up depends on: the model file (path, size, modification time), gear,
        load case and grid."""
        try:
            st = Path(self.model).stat()
            stamp = (st.st_size, st.st_mtime_ns)
        except OSError:
            stamp = None
        return (str(Path(self.model).resolve()), stamp, self.gear, self.load_case, int(self.n_speeds))

    def _setup(self, powertrain=None):
        """Limits, engine, grid, checks and kernel of the gear (cached for the model's own, also
        across the pickled copies of this evaluator in one process)."""
        if powertrain is None and self._shared is not None:
            return self._shared
        if powertrain is None:
            hit = _PROCESS_SETUPS.get(self._key())
            if hit is not None:
                self._shared = hit
                return hit
        from ..assessment.core import (GearKernel, _build_checks, _core, default_engine, limits_for,
                                       operating_range)
        from ..assessment.response import GearEvaluator
        pt = self.powertrain if powertrain is None else powertrain
        eng = self._shared["engine"] if self._shared is not None else default_engine()
        lim = self._shared["limits"] if self._shared is not None else limits_for(pt)
        lim.check_model(pt)
        lo, hi = operating_range(pt, eng)
        grid = _core.speed_grid(lo, hi, self.n_speeds)
        k = _core.order_list(None, lim.max_order, eng)
        rated = lim.rated_speed_rpm or eng.rated_speed_rpm
        system = pt.for_gear(self.gear)
        checks, nodes = _build_checks(system, lim, rated)
        ev = GearEvaluator(system, eng, k, nodes=nodes)
        ker = GearKernel(ev, checks, lim.synthesis)
        cases = lim.expand_load_cases([self.load_case], eng)
        counted = [i for i, ch in enumerate(checks) if ch.counts]
        comp = [f"{checks[i].name} {checks[i].quantity}" for i in counted]
        out = {"engine": eng, "limits": lim, "grid": grid, "checks": checks, "kernel": ker,
               "cases": cases, "counted": counted, "components": comp}
        if powertrain is None:
            self._shared = out
            if len(_PROCESS_SETUPS) >= _MAX_SETUPS:
                _PROCESS_SETUPS.pop(next(iter(_PROCESS_SETUPS)))
            _PROCESS_SETUPS[self._key()] = out
        return out

    # ------------------------------------------------------------------ samples
    def _split(self, cols):
        """Columns → (coupling k_cs, coupling κ, gain {cyl: col}, phase {cyl: col}, rest)."""
        kcs = kap = None
        gain, phase, rest = {}, {}, []
        cyl = set(self.cylinder_names)
        for name in cols:
            if name.startswith(EXCITATION_PREFIX):
                kind, _, c = name[len(EXCITATION_PREFIX):].partition(".")
                if kind not in ("gain", "phase_deg") or c not in cyl:
                    raise ModelError("unknown excitation column; use excitation.gain.<cyl> or "
                                     "excitation.phase_deg.<cyl> with a cylinder of the engine ("
                                     + ", ".join(self.cylinder_names) + ")",
                                     source=self.model, field="parameters", value=name)
                (gain if kind == "gain" else phase)[c] = name
                continue
            obj, _, prop = name.rpartition(".")
            if obj == self.coupling and prop in ("static_stiffness", "stiffness"):
                kcs = name
            elif obj == self.coupling and prop == "kappa":
                kap = name
            else:
                rest.append(name)
        return kcs, kap, gain, phase, rest

    def _response_cases(self, shared, row, kcs, kap, gain, phase):
        """The kernel cases of one sample (one per concrete load case)."""
        from ..assessment.kernel import ResponseCase
        eng = shared["engine"]
        names = self.cylinder_names
        g = tuple(float(row[gain[c]]) if c in gain else 1.0 for c in names) if gain else None
        if g is not None and any(not np.isfinite(x) or x < 0 for x in g):
            raise ModelError("a cylinder gain must be finite and >= 0", source=self.model,
                             field="excitation.gain", value=list(g))
        ph = tuple(np.deg2rad(float(row[phase[c]])) if c in phase else 0.0 for c in names) if phase else None
        k_cs = float(row[kcs]) if kcs else None
        kappa = float(row[kap]) if kap else None
        if k_cs is not None and not (np.isfinite(k_cs) and k_cs > 0):
            raise ModelError("a sampled coupling stiffness must be positive and finite", source=self.model,
                             field=kcs, value=k_cs)
        if kappa is not None and not (np.isfinite(kappa) and kappa >= 0):
            raise ModelError("a sampled damping factor must be >= 0 and finite", source=self.model,
                             field=kap, value=kappa)
        out = []
        for case in shared["cases"]:
            dead = (eng.cylinder_index(case.misfire),) if case.misfire is not None else ()
            out.append(ResponseCase(float(case.load), dead, k_cs, kappa, g, ph))
        return out

    def sample_kernel(self, shared=None):
        """The :class:`~torsionlab.assessment.sample_kernel.SampleKernel` of the gear (kept with
        the shared set-up; None where the kernel has no fast path)."""
        from ..assessment.sample_kernel import SampleKernel
        shared = self._setup() if shared is None else shared
        key = "samples" if self.kernel == "numpy" else f"samples:{self.kernel}"
        if key not in shared:
            ker = shared["kernel"]
            shared[key] = (SampleKernel(ker, shared["grid"], shared["limits"].refinement, accel=self.kernel)
                           if SampleKernel.supports(ker) else None)
        return shared[key]

    def _margins(self, shared, rcases):
        """Component margins (n_samples, n_components) of the cases (samples × load cases)."""
        counted = shared["counted"]
        nc = len(shared["cases"])
        # the fast path where it is faster: the shared base (not a sample's own model) and no
        # changed cylinder (misfire and scatter cases keep the kernel's per-throw path)
        fast = self.fast and shared is self._shared and not any(c.per_cylinder for c in rcases)
        sk = self.sample_kernel(shared) if fast else None
        if sk is not None:
            um = sk.maxima(rcases)[0][:, counted]
        else:
            from ..assessment.core import _refine_sets
            ref = shared["limits"].refinement
            _, _, _, U = _refine_sets(shared["kernel"], shared["grid"], rcases, ref["tolerance"],
                                      ref["candidate_fraction"], ref["max_iterations"], cache=True,
                                      values=False)
            um = np.array([np.where(np.isfinite(u[counted]), u[counted], np.inf).max(axis=1) for u in U])
        # margin = limit/|value| at the largest utilisation u = |value|/limit (as assess: a
        # non-finite u governs; u = 0, a zero value, has no margin)
        um = um.reshape(len(rcases), len(counted))
        with np.errstate(divide="ignore"):
            m = np.where(um == 0.0, np.nan, 1.0 / um)
        # the smallest over the load case's concrete cases (NaN only where no case defines one)
        return np.fmin.reduce(m.reshape(-1, nc, len(counted)), axis=1)

    def _component_frame(self, shared, m):
        df = pd.DataFrame(m, columns=shared["components"])
        return df.T.groupby(level=0, sort=True).min().T   # components are unique per gear; sorted

    def __call__(self, inputs: pd.DataFrame) -> pd.DataFrame:
        from threadpoolctl import threadpool_limits
        with threadpool_limits(1):             # small blocks: BLAS threads would only spin
            return self._call(inputs)

    def _call(self, inputs: pd.DataFrame) -> pd.DataFrame:
        cols = [c for c in inputs.columns if "." in c]
        shared = self._setup()
        kcs, kap, gain, phase, rest = self._split(cols)
        rows = inputs[cols].to_dict(orient="records")
        if not rest:
            rc = [c for row in rows for c in self._response_cases(shared, row, kcs, kap, gain, phase)]
            m = self._margins(shared, rc) if rc else np.zeros((0, len(shared["counted"])))
        else:
            m = np.full((len(rows), len(shared["counted"])), np.nan)
            for r, row in enumerate(rows):
                pt = apply_parameters(self.powertrain, {n: row[n] for n in rest})
                own = self._setup(pt)
                if own["components"] != shared["components"]:
                    raise ModelError("a sampled parameter changed the assessed components",
                                     source=self.model, field="parameters", value=rest)
                rc = self._response_cases(own, row, kcs, kap, gain, phase)
                m[r] = self._margins(own, rc)[0]
        df = self._component_frame(shared, m)
        if self._columns is None:
            self._columns = list(df.columns)
        df = df.reindex(columns=self._columns).reset_index(drop=True)
        df["worst"] = df.min(axis=1)
        return df
