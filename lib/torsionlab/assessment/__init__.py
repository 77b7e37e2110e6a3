"""Engineering assessment (issue 10): permissible values, load cases, verdict, damage, selection.

* :func:`assess` → :class:`AssessmentResult` (``.verdict``, ``.components``, ``.governing()``,
  ``.barred_speed_ranges_rpm``, ``.damage``, ``.to_json()``) — contract 5;
* :mod:`.data` — limits files and duty cycles (``validate_section`` for the model's
  ``assessment:`` key, contract 1);
* :mod:`.methods` — permissible shaft stress (machine-design method with Marin factors and a
  mean-stress criterion; IACS UR M68 form, unverified), DIN 740-2 coupling terms, damping power,
  Basquin / Miner;
* :mod:`.freeend` — the crank free end at one operating point (angle, twist, acceleration, mode);
* :mod:`.selection` — coupling catalogue ranking and the continuous k_cs / κ optimum;
* :mod:`.kernel` — :class:`~.kernel.GearKernel`, every check of one gear for many load cases (or
  study samples) in one vectorised evaluation on the shared modal base (the engine of
  :func:`assess` and of the study evaluator).
"""
import importlib

#: public name -> submodule; imported on first use (PEP 562), so that loading a model whose
#: ``assessment:`` key is validated (``.data``) does not import pandas, scipy.optimize and the
#: forced-response solvers (the CLI's cold start, issue 15)
_LAZY = {**{n: "core" for n in ("COLUMNS", "AssessmentResult", "assess", "duty_damage", "limits_for",
                                "operating_range")},
         **{n: "data" for n in ("DutyCycle", "Limits", "LoadCase", "load_duty_cycle", "load_limits",
                                "limits_from_dict", "validate_section")}}

__all__ = ["assess", "AssessmentResult", "COLUMNS", "duty_damage", "limits_for", "operating_range",
           "Limits", "LoadCase", "DutyCycle", "load_limits", "limits_from_dict", "load_duty_cycle",
           "validate_section"]


def __getattr__(name):
    try:
        module = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
