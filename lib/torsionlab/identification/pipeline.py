"""End-to-end identification: bench CSV (either format) → FRF points → parameters."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import FitError, DataError
from .frf_extraction import extract_frf
from .harmonic_balance import MAX_START_POINTS, check_resonance_inside, hb_fit, n_monotone_runs
from .io import FRFData, RawRecord, read_bench_csv, validate_frf
from .paper_method import paper_fit

__all__ = ["identify", "identify_frf", "identify_raw", "identify_record", "identify_series",
           "to_frf", "same_points"]


def to_frf(data, **extract_kw) -> FRFData:
    """A path, :class:`RawRecord` or :class:`FRFData` → validated :class:`FRFData`."""
    if not isinstance(data, (FRFData, RawRecord)):
        data = read_bench_csv(data)
    if isinstance(data, RawRecord):
        data = extract_frf(data, **extract_kw)
    return validate_frf(data)


def identify_frf(frf: FRFData, inertia: float | None = None, *, loss: str = "soft_l1",
                 delta_e: float = 1e-6):
    """Identify the coupling from amplitude–frequency points.

    The paper's method (Eq. 21–23) runs first and seeds the harmonic-balance fit;
    if it fails (e.g. P₁ ≤ 0 on noisy data) the HB fit starts from peak estimates
    and the paper's estimate is reported as missing.

    Parameters
    ----------
    frf : FRFData
    inertia : float, optional
        Effective inertia of the twist coordinate [kg·m²] (J₁ with the output held).

    Returns
    -------
    IdentificationResult
    """
    if inertia is not None and not (np.isfinite(inertia) and inertia > 0):
        raise DataError("inertia must be a positive number", source="--inertia",
                        field="inertia", value=inertia)
    frf = validate_frf(frf)
    src = frf.source
    omega, a = frf.omega, frf.amplitude_rad
    check_resonance_inside(omega, a, src)
    paper, paper_error = None, None
    n_paper = len(a)
    try:
        if len(a) > MAX_START_POINTS:  # the paper's estimate only seeds/compares: subsample
            sub = np.unique(np.linspace(0, len(a) - 1, MAX_START_POINTS).round().astype(int))
            n_paper = len(sub)
            paper = paper_fit(omega[sub], a[sub], delta_e=delta_e, source=src)
        else:
            paper = paper_fit(omega, a, delta_e=delta_e, source=src)
        seed = (paper.omega0, paper.mu, paper.alpha, paper.k1)
    except FitError as exc:
        paper_error, seed = str(exc), None
    # points in measured order: follow the branch of the sweep (up, down, up + down)
    branch = "follow" if n_monotone_runs(frf.frequency_hz) <= 3 else "nearest"
    try:
        res = hb_fit(omega, a, seed=seed, loss=loss, inertia=inertia, source=src, paper=paper,
                     branch=branch)
    except FitError:
        if branch != "follow":
            raise
        branch = "nearest"
        res = hb_fit(omega, a, seed=seed, loss=loss, inertia=inertia, source=src, paper=paper,
                     branch=branch)
    res.data = {"format": frf.fmt, "n_points": int(len(a)), "sweep_direction": frf.direction,
                "frequency_range_hz": [float(np.min(frf.frequency_hz)),
                                       float(np.max(frf.frequency_hz))]}
    if frf.kind:
        res.data["sweep_kind"] = frf.kind
    if paper_error:
        res.data["paper_method_error"] = paper_error
    if n_paper != len(a):
        res.data["paper_method_points"] = int(n_paper)
    if frf.mean_twist_rad is not None:
        res.data["mean_twist_rad"] = frf.mean_twist_rad
        res.data["mean_torque_Nm"] = frf.mean_torque_Nm
    if frf.torque_amplitude_Nm is not None:
        T = float(np.median(frf.torque_amplitude_Nm))
        res.checks["torque1_amplitude_Nm"] = T
        if inertia is not None:
            # amplitude-only forcing F = T_amp/J: compare with the measured torque
            res.checks["forcing_times_inertia_Nm"] = res.forcing * inertia
            res.checks["forcing_relative_error"] = res.forcing * inertia / T - 1
        else:
            # with the measured torque, F = T/J gives an inertia estimate
            res.checks["inertia_from_forcing_kgm2"] = T / res.forcing
    return res


def identify(data, inertia: float | None = None, **kw):
    """Identify from a CSV path (either DESIGN.md format), a RawRecord or FRFData.

    Amplitude points → :func:`identify_frf` (harmonic balance). A raw time series →
    :func:`identify_raw` (equation-of-motion fit of the record, with the harmonic-balance
    fit of the extracted points beside it).
    """
    if not isinstance(data, (FRFData, RawRecord)):
        data = read_bench_csv(data)
    if isinstance(data, RawRecord):
        return identify_raw(data, inertia, **kw)
    return identify_frf(validate_frf(data), inertia, **kw)


def same_points(a: FRFData, b: FRFData) -> bool:
    """True when two point sets are the same input to :func:`identify_frf`: equal (bit for
    bit) frequencies, amplitudes and torque amplitudes, and the same mean twist, mean
    torque, format, sweep kind and source — everything :func:`identify_frf` reads."""
    def eq(x, y):
        if x is None or y is None:
            return x is None and y is None
        return np.array_equal(np.asarray(x, float), np.asarray(y, float))
    return (eq(a.frequency_hz, b.frequency_hz) and eq(a.amplitude_rad, b.amplitude_rad)
            and eq(a.torque_amplitude_Nm, b.torque_amplitude_Nm)
            and eq(a.mean_twist_rad, b.mean_twist_rad) and eq(a.mean_torque_Nm, b.mean_torque_Nm)
            and a.fmt == b.fmt and a.kind == b.kind and a.source == b.source)


def identify_raw(rec: RawRecord, inertia: float | None = None, *, amplitude_fit: bool = True,
                 reuse=None, **kw):
    """Identify the coupling from a raw record: the equation of motion fitted to the
    time series (:func:`~torsionlab.identification.eom_fit.eom_fit`: no steady state,
    sweep rate or one-term truncation assumed) is the result; the amplitude points
    extracted per step/band and their harmonic-balance fit are reported beside it under
    ``amplitude_method`` (with the extractor's step report), as a cross-check.

    Parameters
    ----------
    amplitude_fit : bool
        ``False``: the points are extracted (they give the torque amplitude, the sweep
        direction and the step report) but not fitted; ``amplitude_method`` says so and
        there are no ``checks`` and no paper-method result. Every equation-of-motion
        number is the same as with the cross-check (it does not depend on it).
    reuse : (FRFData, IdentificationResult), optional
        Points and their fit ``identify_frf(points, inertia, **kw)`` done before (same
        ``inertia`` and options): when this record's extraction gives the same points
        (:func:`same_points`) that result is the cross-check instead of fitting them again
        (the fit is deterministic: same points, same result); otherwise the points are fitted.
    """
    from scipy import stats
    from .eom_fit import eom_fit
    from .result import IdentificationResult, Parameter
    if inertia is not None and not (np.isfinite(inertia) and inertia > 0):
        raise DataError("inertia must be a positive number", source="--inertia",
                        field="inertia", value=inertia)
    src = rec.source
    eom = eom_fit(rec, inertia)
    hb, hb_error, frf = None, None, None
    try:
        mu_e, w0_e = eom.value("mu_per_s"), eom.value("omega0_rad_s")
        frf = extract_frf(rec, decay=(mu_e, w0_e * np.sqrt(max(1 - (mu_e / w0_e) ** 2, 0.0))))
        if not amplitude_fit:
            pass
        elif reuse is not None and reuse[1].inertia == inertia and \
                same_points(validate_frf(frf), reuse[0]):
            hb = reuse[1]
        else:
            hb = identify_frf(frf, inertia, **kw)
    except (FitError, DataError) as exc:
        hb_error = str(exc)
    J = eom.coef["J"]
    T_amp = float(np.sqrt(2) * np.std(rec.torque1_Nm - np.mean(rec.torque1_Nm)))
    if frf is not None and frf.torque_amplitude_Nm is not None:
        T_amp = float(np.median(frf.torque_amplitude_Nm))
    dof = eom.quality["dof"]
    tq = stats.t.ppf(0.975, dof)
    der = eom.derived

    def par(name, key, unit, factor=1.0):
        v, e = der[key]
        v, e = v * factor, e * factor
        return Parameter(name, v, e, v - tq * e, v + tq * e, unit)
    params = {"omega0": par("omega0", "omega0_rad_s", "rad/s"),
              "mu": par("mu", "mu_per_s", "1/s"),
              "alpha": par("alpha", "alpha", "1/(rad^2 s^2)")}
    F = T_amp / J
    T_se = 0.0
    if frf is not None and frf.torque_amplitude_Nm is not None and len(frf.frequency_hz) > 2:
        T_se = float(1.2533 * np.std(frf.torque_amplitude_Nm) / np.sqrt(len(frf.frequency_hz)))
    F_se = F * float(np.hypot(der["inertia_kgm2"][1] / J, T_se / T_amp))
    params["forcing"] = Parameter("forcing", F, F_se, F - tq * F_se, F + tq * F_se, "rad/s^2")
    params["natural_frequency_hz"] = par("natural_frequency_hz", "natural_frequency_hz", "Hz")
    params["damping_ratio"] = par("damping_ratio", "damping_ratio", "1")
    if inertia is not None:
        params["stiffness_Nm_per_rad"] = par("stiffness_Nm_per_rad",
                                             "tangent_stiffness_Nm_per_rad", "N m/rad")
        params["damping_Nms_per_rad"] = par("damping_Nms_per_rad", "damping_Nms_per_rad",
                                            "N m s/rad")
    res = IdentificationResult(
        method="equation of motion fitted to the time series (modulating functions; "
               "Duffing coupling T_c = k1 d + k3 d^3 with viscous damping, forced by the "
               "measured torque)",
        params=params, quality=dict(eom.quality), inertia=inertia, source=src,
        paper=hb.paper if hb is not None else None)
    res.interval_method = {"all": "Student t on the larger of the HC1 sandwich standard "
                                  "error and a delete-a-block jackknife over consecutive "
                                  "blocks of windows (model-form / drift term)"}
    direction = frf.direction if frf is not None else _direction_from_torque(rec)
    if direction == "mixed" and frf is not None and n_monotone_runs(frf.frequency_hz) > 2:
        # a stray extracted point makes a one-way sweep look mixed: the torque decides
        direction = _direction_from_torque(rec)
    res.data = {"format": "raw", "sweep_kind": frf.kind if frf is not None else None,
                "sweep_direction": direction, "n_samples": int(len(rec.time_s)),
                "duration_s": float(rec.time_s[-1] - rec.time_s[0]),
                "mean_twist_rad": der["mean_twist_rad"][0],
                "mean_torque_Nm": float(np.mean(rec.torque1_Nm)),
                "torque1_amplitude_Nm": T_amp}
    if frf is not None:
        res.data["n_points"] = int(len(frf.frequency_hz))
        res.data["frequency_range_hz"] = [float(np.min(frf.frequency_hz)),
                                          float(np.max(frf.frequency_hz))]
    if inertia is None:
        res.extra["inertia_estimate_kgm2"] = {"value": der["inertia_kgm2"][0],
                                              "stderr": der["inertia_kgm2"][1]}
    cpl = {"k_cs_Nm_per_rad": der["k_cs_Nm_per_rad"], "inv_q2_Nm_per_rad3":
           der["inv_q2_Nm_per_rad3"], "tangent_stiffness_Nm_per_rad":
           der["tangent_stiffness_Nm_per_rad"], "damping_Nms_per_rad":
           der["damping_Nms_per_rad"], "mean_twist_rad": der["mean_twist_rad"]}
    res.extra["coupling_eq24"] = {
        k: {"value": v[0], "stderr": v[1], "ci": [v[0] - tq * v[1], v[0] + tq * v[1]]}
        for k, v in cpl.items()}
    res.extra["coupling_eq24"]["note"] = (
        "Eq. 24 from one record: 1/q1 = k1 (k_cs), 1/q2 = 3 k3; tangent stiffness at the "
        "static mean twist k1 + 3 k3 d^2" + ("" if inertia is not None else
                                              " (inertia estimated with the others)"))
    if hb is not None:
        hd = hb.to_dict()
        hd.pop("data", None)
        res.extra["amplitude_method"] = hd
        res.checks = dict(hb.checks)
        for k in ("steps", "steady_state"):
            if k in frf.extra and not isinstance(frf.extra[k], np.ndarray):
                res.data[k] = frf.extra[k]
    elif hb_error is None and not amplitude_fit:
        res.extra["amplitude_method"] = {"skipped": "amplitude points extracted, not fitted "
                                                    "(amplitude_fit=False)"}
        for k in ("steps", "steady_state"):
            if k in frf.extra and not isinstance(frf.extra[k], np.ndarray):
                res.data[k] = frf.extra[k]
    else:
        res.extra["amplitude_method"] = {"error": hb_error}
    return res


def identify_record(data, inertia: float | None = None, **kw):
    """Both identifications of a raw record, as the report shows them side by side.

    Returns ``(frf, amplitude, eom)``, equal to ``frf = to_frf(data)``,
    ``amplitude = identify(frf, inertia, **kw)`` (harmonic balance on the points extracted
    without a decay time) and ``eom = identify(data, inertia, **kw)`` (the equation of
    motion on the time series, with the harmonic-balance fit of the decay-aware extraction
    as its cross-check). The file is read once, and when both extractions give the same
    points (every step steady: the usual case) their harmonic-balance fit is done once
    (:func:`identify_raw`'s ``reuse``).
    """
    rec = data if isinstance(data, (FRFData, RawRecord)) else read_bench_csv(data)
    if not isinstance(rec, RawRecord):
        raise DataError("identify_record needs a raw record (time series)",
                        source=getattr(rec, "source", str(data)), field="header",
                        value=getattr(rec, "fmt", None))
    frf = to_frf(rec)
    amplitude = identify_frf(frf, inertia, **kw)
    eom = identify_raw(rec, inertia, reuse=(frf, amplitude), **kw)
    return frf, amplitude, eom


def _direction_from_torque(rec) -> str:
    from .frf_extraction import instantaneous_frequency
    _, f = instantaneous_frequency(rec.time_s, rec.torque1_Nm, smooth_s=0.5)
    n = len(f)
    a, b = np.median(f[n // 10: n // 5]), np.median(f[-n // 5: -n // 10])
    return "up" if b > a else "down"


def identify_series(paths, inertia: float, *, known=None):
    """Identify each data set of a mean-torque series (raw records) → (DataFrame, Eq. 24 fit).

    Columns: ``file``, ``mean_torque_Nm``, ``mean_twist_rad``, ``stiffness_Nm_per_rad``,
    ``stiffness_se``, ``natural_frequency_hz``, ``damping_ratio``.

    Parameters
    ----------
    paths : iterable of path
        Raw records, one per mean torque.
    inertia : float
        Effective inertia of the twist coordinate [kg·m²].
    known : mapping, optional
        ``path → result`` of files already identified by ``identify(path, inertia=inertia)``
        (the same call, so the same result: identification is deterministic); those files
        are not identified again (the report's notebook identifies one of them before).

    The other files get the equation-of-motion fit without the harmonic-balance
    cross-check (:func:`identify_raw` with ``amplitude_fit=False``): the columns come from
    the equation of motion only and are the same either way.
    """
    import pandas as pd
    from .stiffness_angle import fit_stiffness_angle
    done = {str(Path(k).resolve()): v for k, v in (known or {}).items()}
    rows = []
    for p in paths:
        r = done.get(str(Path(p).resolve()))
        if r is None:
            data = read_bench_csv(p)
            if not isinstance(data, RawRecord):
                raise DataError("a stiffness-vs-twist series needs raw records (mean twist)",
                                source=str(p), field="header", value=data.fmt)
            r = identify_raw(data, inertia, amplitude_fit=False)
        if "mean_twist_rad" not in r.data:
            raise DataError("a stiffness-vs-twist series needs raw records (mean twist)",
                            source=str(p), field="header", value=r.data.get("format"))
        rows.append({"file": str(p), "mean_torque_Nm": r.data["mean_torque_Nm"],
                     "mean_twist_rad": r.data["mean_twist_rad"],
                     "stiffness_Nm_per_rad": r.value("stiffness_Nm_per_rad"),
                     "stiffness_se": r.params["stiffness_Nm_per_rad"].stderr,
                     "natural_frequency_hz": r.value("natural_frequency_hz"),
                     "damping_ratio": r.value("damping_ratio")})
    df = pd.DataFrame(rows)
    fit = fit_stiffness_angle(df.mean_twist_rad, df.stiffness_Nm_per_rad, df.stiffness_se)
    return df, fit
