"""Evaluators: from a batch of parameter samples to a margin per component.

An evaluator is a picklable callable ``evaluator(inputs: DataFrame) -> DataFrame``
(one row per sample, one column of margin = limit/|value| per component, and
``worst``) with a method ``nominal(name) -> float | None`` that gives a
parameter's value in the model (the default mean of its distribution).
Parameters are named ``<node>.inertia``, ``<element>.stiffness`` (the static
stiffness; ``static_stiffness`` is accepted for the coupling's k_cs) and
``<coupling>.working_torque`` (Eq. 2's T0).

:class:`HarmonicMarginEvaluator` is the small, exact one: element torques of a
train under one harmonic torque, against torque limits. The assessment-based
evaluator (every component of a gear against its permissible values) is
:class:`AssessmentEvaluator`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import ModelError

__all__ = ["apply_parameters", "parameter_value", "HarmonicMarginEvaluator", "evaluator_for",
           "SUPPORTED_PROPERTIES"]

SUPPORTED_PROPERTIES = ("inertia", "stiffness", "static_stiffness", "working_torque", "kappa")


def _split(name: str, source) -> tuple:
    obj, _, prop = name.rpartition(".")
    if not obj or prop not in SUPPORTED_PROPERTIES:
        raise ModelError(f"unknown parameter property; use <name>.{{{', '.join(SUPPORTED_PROPERTIES)}}}",
                         source=source, field="parameters", value=name)
    return obj, prop


def parameter_value(powertrain, name: str) -> float:
    """The model's value of parameter ``name`` (SI)."""
    obj, prop = _split(name, powertrain.source)
    if prop == "inertia":
        return float(powertrain.node(obj).inertia)
    e = powertrain.element(obj)
    if prop == "kappa":
        raise ModelError("kappa (a coupling damping factor override) has no single model value; "
                         "give its distribution in absolute terms", source=powertrain.source,
                         field="parameters", value=name)
    if prop in ("stiffness", "static_stiffness"):
        return float(e.stiffness)
    if e.coupling is None:
        raise ModelError("working_torque is a coupling parameter", source=powertrain.source,
                         field="parameters", value=name)
    return float(e.coupling.T0)


def apply_parameters(powertrain, values: dict):
    """Copy of ``powertrain`` with the named parameters set (SI values)."""
    pt = powertrain
    for name, v in values.items():
        obj, prop = _split(name, powertrain.source)
        v = float(v)
        if not np.isfinite(v) or (prop != "working_torque" and v <= 0):
            raise ModelError("a sampled parameter value must be positive and finite",
                             source=powertrain.source, field=name, value=v)
        if prop == "kappa":
            raise ModelError("kappa is varied by the assessment evaluator only", source=powertrain.source,
                             field=name, value=v)
        if prop == "inertia":
            pt = pt.with_node_inertia(obj, v)
        elif prop in ("stiffness", "static_stiffness"):
            pt = pt.with_element_stiffness(obj, v)
        else:
            pt = pt.with_coupling_torque(v, obj)
    return pt


def _load(model):
    from ..model import load_model, model_from_dict
    if isinstance(model, dict):
        return model_from_dict(model)
    return load_model(model)


@dataclass
class HarmonicMarginEvaluator:
    """Margins of element torques under one harmonic torque.

    ``T(t) = T̂ cos(ωt)`` at node ``excite``; the steady-state torque amplitude
    of each limited element ``|z_e(ω) b_eᵀ q|`` (``q = Z(ω)⁻¹ f``, Eq. 7) gives
    the margin ``limit_e / |T_e|``.

    Parameters
    ----------
    model : path or dict
        Model file or mapping.
    excite : str
        Node of the harmonic torque.
    frequency_hz : float
    torque_amplitude : float
        T̂ [N·m].
    limits : dict
        Element name → permissible torque amplitude [N·m].
    gear : str, optional
    """

    model: object
    excite: str
    frequency_hz: float
    torque_amplitude: float
    limits: dict
    gear: str | None = None
    _pt: object = field(default=None, init=False, repr=False, compare=False)

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_pt"] = None  # rebuilt in the worker
        return state

    @property
    def powertrain(self):
        if self._pt is None:
            self._pt = _load(self.model if isinstance(self.model, dict) else Path(self.model))
        return self._pt

    def nominal(self, name: str) -> float:
        return parameter_value(self.powertrain, name)

    def __call__(self, inputs: pd.DataFrame) -> pd.DataFrame:
        w = 2 * np.pi * float(self.frequency_hz)
        names = list(self.limits)
        out = np.empty((len(inputs), len(names)))
        cols = [c for c in inputs.columns if "." in c]
        for r, row in enumerate(inputs[cols].itertuples(index=False)):
            pt = apply_parameters(self.powertrain, dict(zip(cols, row)))
            s = pt.for_gear(self.gear)
            Z = s.dynamic_stiffness(np.array([w]))[0]
            q = np.linalg.solve(Z, self.torque_amplitude * s.force_vector(self.excite))
            z = s.element_complex_stiffness(np.array([w]))[0]
            for j, n in enumerate(names):
                i = s.element_index(n)
                out[r, j] = self.limits[n] / abs(z[i] * (s.B[i] @ q))
        df = pd.DataFrame(out, columns=[f"{n} torque" for n in names])
        df["worst"] = df.min(axis=1)
        return df


def evaluator_for(spec):
    """The evaluator a study file asks for (``evaluate.kind``)."""
    ev = spec.evaluate
    gear = spec.gears[0] if spec.gears else None
    if len(spec.gears) > 1:
        raise ModelError("a study evaluates one gear; run one study per gear", source=spec.source,
                         field="gears", value=list(spec.gears))
    if ev["kind"] == "harmonic_torque":
        e = HarmonicMarginEvaluator(str(spec.model), ev["excite"], float(ev["frequency_hz"]),
                                    float(ev["torque_amplitude"]),
                                    {str(k): float(v) for k, v in ev["limits"].items()}, gear)
        pt = e.powertrain
        pt.node(e.excite)
        for n in e.limits:
            pt.element(n)
        return e
    from .assessment_evaluator import AssessmentEvaluator
    kw = {}
    if "n_speeds" in ev:
        kw["n_speeds"] = int(ev["n_speeds"])
    if "kernel" in ev:
        from ..assessment.sample_kernel import numba_available
        if ev["kernel"] == "numba" and not numba_available():
            raise ModelError("evaluate.kernel numba needs numba (pip install -e '.[fast]')",
                             source=spec.source, field="evaluate.kernel", value=ev["kernel"])
        kw["kernel"] = str(ev["kernel"])
    return AssessmentEvaluator(str(spec.model), gear, spec.load_case, **kw)
