"""Bench-data CSV reading, validation and format detection (DESIGN.md "Bench data").

Two formats, recognised by their header row:

* amplitude–frequency points ``frequency_hz,amplitude_rad`` (zero-to-peak twist
  amplitude of θ₁ − θ₂, in the order measured);
* raw time series ``time_s,theta1_rad,torque1_Nm,theta2_rad,torque2_Nm``.

Every defect raises :class:`~torsionlab.errors.DataError` naming the file, the
row/column and the offending value.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import DataError

__all__ = ["AMPLITUDE_COLUMNS", "RAW_COLUMNS", "FRFData", "RawRecord", "read_bench_csv",
           "detect_format", "sweep_direction", "validate_frf"]

AMPLITUDE_COLUMNS = ("frequency_hz", "amplitude_rad")
RAW_COLUMNS = ("time_s", "theta1_rad", "torque1_Nm", "theta2_rad", "torque2_Nm")
MIN_FRF_POINTS = 8
MIN_RAW_SAMPLES = 64
#: Plausibility limits (absolute values) of bench data: a coupling twist amplitude above
#: 10 rad or an excitation above 1 MHz is not a coupling test but a unit or export error,
#: and such magnitudes would overflow the fits (squares and cubes of 1e300). Raw columns:
#: time up to 1e9 s, angles up to 1e9 rad (absolute angles of a turning rig), torques up
#: to 1e12 N·m.
LIMITS = {"frequency_hz": 1e6, "amplitude_rad": 10.0, "time_s": 1e9, "theta1_rad": 1e9,
          "theta2_rad": 1e9, "torque1_Nm": 1e12, "torque2_Nm": 1e12}
#: Raw records: a time step more than 1.5× the median is a gap; one that deviates from the
#: median by more than 1 % otherwise is uneven sampling; both are refused (the harmonic
#: fits assume a uniform clock). Jitter below 1 % is resampled onto the median step.
GAP_FACTOR = 1.5
UNEVEN_REL = 0.01


def sweep_direction(frequency_hz) -> str:
    """``"up"``, ``"down"`` or ``"mixed"`` from the order of the frequencies."""
    d = np.diff(np.asarray(frequency_hz, float))
    if len(d) == 0:
        return "single"
    if np.all(d > 0):
        return "up"
    if np.all(d < 0):
        return "down"
    return "mixed"


@dataclass
class FRFData:
    """Amplitude–frequency points of the coupling twist.

    Attributes
    ----------
    frequency_hz, amplitude_rad : ndarray
        Excitation frequency [Hz] and zero-to-peak twist amplitude [rad], in
        measured order.
    phase_deg : ndarray or None
        Phase of the twist relative to the torque-1 fundamental [deg] (raw data only).
    torque_amplitude_Nm : ndarray or None
        Fundamental amplitude of torque 1 at each point [N·m] (raw data only).
    source : str
        File name (for messages).
    mean_twist_rad, mean_torque_Nm : float or None
        Mean twist and mean input torque of a raw record.
    fmt : str
        ``"amplitude"`` or ``"raw"``; ``kind`` is ``"stepped"``/``"continuous"`` for raw data.
    """

    frequency_hz: np.ndarray
    amplitude_rad: np.ndarray
    source: str = "<data>"
    phase_deg: np.ndarray | None = None
    torque_amplitude_Nm: np.ndarray | None = None
    mean_twist_rad: float | None = None
    mean_torque_Nm: float | None = None
    fmt: str = "amplitude"
    kind: str | None = None
    extra: dict = field(default_factory=dict)

    @property
    def omega(self) -> np.ndarray:
        """Excitation angular frequency Ω [rad/s]."""
        return 2 * np.pi * np.asarray(self.frequency_hz, float)

    @property
    def direction(self) -> str:
        """Sweep direction of the points (``up``/``down``/``mixed``)."""
        return sweep_direction(self.frequency_hz)

    def to_frame(self):
        """The points as a pandas DataFrame (SI units in column names)."""
        import pandas as pd
        d = {"frequency_hz": self.frequency_hz, "amplitude_rad": self.amplitude_rad}
        if self.phase_deg is not None:
            d["phase_deg"] = self.phase_deg
        if self.torque_amplitude_Nm is not None:
            d["torque_amplitude_Nm"] = self.torque_amplitude_Nm
        for k, v in self.extra.items():
            if np.ndim(v) == 1 and len(v) == len(self.frequency_hz):
                d[k] = v
        return pd.DataFrame(d)


@dataclass
class RawRecord:
    """Raw sine-sweep time series (DESIGN.md columns, SI units)."""

    time_s: np.ndarray
    theta1_rad: np.ndarray
    torque1_Nm: np.ndarray
    theta2_rad: np.ndarray
    torque2_Nm: np.ndarray
    source: str = "<data>"

    @classmethod
    def from_dict(cls, d: dict, source: str = "<data>") -> "RawRecord":
        rec = cls(*(np.asarray(d[k], float) for k in RAW_COLUMNS), source=source)
        rec.validate()
        return rec

    @property
    def twist(self) -> np.ndarray:
        """θ₁ − θ₂ [rad]."""
        return self.theta1_rad - self.theta2_rad

    def validate(self) -> None:
        """Finite values, at least 64 samples, strictly increasing time."""
        for name in RAW_COLUMNS:
            _check_finite(getattr(self, name), name, self.source)
        if len(self.time_s) < MIN_RAW_SAMPLES:
            raise DataError(f"too few samples in the raw record (need at least {MIN_RAW_SAMPLES})",
                            source=self.source, field="time_s", value=len(self.time_s))
        dt = np.diff(self.time_s)
        bad = np.flatnonzero(dt <= 0)
        if bad.size:
            i = int(bad[0]) + 1
            raise DataError(f"time is not strictly increasing at data row {i + 1}",
                            source=self.source, field="time_s", value=float(self.time_s[i]))
        check_uniform_sampling(self.time_s, self.source)


def _check_finite(x, name, source, row_offset=0):
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        i = int(bad[0])
        raise DataError(f"non-finite value in data row {i + 1 + row_offset}",
                        source=source, field=name, value=float(x[i]))
    lim = LIMITS.get(name)
    if lim is not None:
        big = np.flatnonzero(np.abs(x) > lim)
        if big.size:
            i = int(big[0])
            raise DataError(f"implausible magnitude in data row {i + 1 + row_offset} "
                            f"(|value| > {lim:g}; a unit or export error?)",
                            source=source, field=name, value=float(x[i]))


def check_uniform_sampling(t, source="<data>"):
    """Raise :class:`DataError` on a gap (a step > 1.5× the median) or uneven sampling
    (a step deviating > 1 % from the median); returns the median step [s]."""
    dt = np.diff(np.asarray(t, float))
    med = float(np.median(dt))
    gap = np.flatnonzero(dt > GAP_FACTOR * med)
    if gap.size:
        i = int(gap[0]) + 1
        raise DataError(f"gap in the time series before data row {i + 1}: time step "
                        f"{dt[i - 1]:.6g} s, the median step is {med:.6g} s (the record must "
                        "be sampled without gaps)", source=source, field="time_s",
                        value=float(t[i]))
    dev = np.abs(dt - med) / med
    uneven = np.flatnonzero(dev > UNEVEN_REL)
    if uneven.size:
        i = int(uneven[0]) + 1
        raise DataError(f"uneven sampling at data row {i + 1}: time step {dt[i - 1]:.6g} s, "
                        f"the median step is {med:.6g} s (more than {100 * UNEVEN_REL:g} % "
                        "apart; resample the record onto a uniform clock)", source=source,
                        field="time_s", value=float(t[i]))
    return med


def validate_frf(data: FRFData) -> FRFData:
    """Check an amplitude–frequency set: finite, positive, at least 8 points."""
    src = data.source
    f = np.asarray(data.frequency_hz, float)
    a = np.asarray(data.amplitude_rad, float)
    _check_finite(f, "frequency_hz", src)
    _check_finite(a, "amplitude_rad", src)
    if len(f) < MIN_FRF_POINTS:
        raise DataError(f"too few amplitude-frequency points (need at least {MIN_FRF_POINTS})",
                        source=src, field="frequency_hz", value=len(f))
    for name, x in (("frequency_hz", f), ("amplitude_rad", a)):
        bad = np.flatnonzero(x <= 0)
        if bad.size:
            i = int(bad[0])
            raise DataError(f"non-positive value in data row {i + 1}", source=src,
                            field=name, value=float(x[i]))
    data.frequency_hz, data.amplitude_rad = f, a
    return data


def detect_format(header, source="<data>") -> str:
    """``"amplitude"`` or ``"raw"`` from a header row; else :class:`DataError`."""
    cols = tuple(c.strip() for c in header)
    if cols == AMPLITUDE_COLUMNS:
        return "amplitude"
    if cols == RAW_COLUMNS:
        return "raw"
    raise DataError("header is neither 'frequency_hz,amplitude_rad' nor "
                    "'time_s,theta1_rad,torque1_Nm,theta2_rad,torque2_Nm'",
                    source=source, field="header", value=",".join(cols))


def read_bench_csv(path):
    """Read a bench CSV; returns :class:`FRFData` or :class:`RawRecord` by its header.

    Raises
    ------
    DataError
        Unknown header, a non-numeric or non-finite cell (row and column named),
        wrong number of cells, too few rows, non-positive frequency/amplitude,
        time not strictly increasing.
    """
    path = Path(path)
    src = str(path)
    with open(path, newline="", encoding="utf-8-sig") as fh:  # BOM accepted (spreadsheets)
        reader = csv.reader(fh)
        try:
            header = next(reader)
        except StopIteration:
            raise DataError("file is empty", source=src, field="header") from None
        except (UnicodeDecodeError, csv.Error) as exc:
            raise DataError("not a readable CSV file", source=src, field="header",
                            value=str(exc)) from None
        fmt = detect_format(header, src)
        cols = AMPLITUDE_COLUMNS if fmt == "amplitude" else RAW_COLUMNS
        arr = _numbers_fast(path, len(cols))
        if arr is None:  # something unusual: the row-by-row reader names the defect
            arr = _numbers_by_row(reader, cols, src)
    if fmt == "amplitude":
        return validate_frf(FRFData(arr[:, 0], arr[:, 1], source=src))
    rec = RawRecord(*(arr[:, i] for i in range(len(cols))), source=src)
    rec.validate()
    return rec


def _numbers_fast(path, n_cols):
    """The data rows of a well-formed file (every line ``n_cols`` finite numbers separated
    by commas, blank lines allowed) parsed by numpy's C reader, which converts each cell
    with the same correctly rounded ``PyOS_string_to_double`` as ``float()``: the same
    array as :func:`_numbers_by_row`, ≈ 5× faster. ``None`` for anything else (a
    defect, quoting, an empty table), which the row-by-row reader then reports."""
    import warnings
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data": None below
            arr = np.loadtxt(path, delimiter=",", skiprows=1, comments=None, ndmin=2,
                             dtype=float, encoding="utf-8-sig", quotechar=None)
    except (ValueError, TypeError, UnicodeDecodeError, OSError):
        return None
    if arr.ndim != 2 or arr.shape[0] == 0 or arr.shape[1] != n_cols or \
            not np.all(np.isfinite(arr)):
        return None
    return arr


def _numbers_by_row(reader, cols, src):
    """The data rows from a csv reader positioned after the header, cell by cell with
    ``float()``; the first defect raises :class:`DataError` naming line, column and value."""
    rows = []
    try:
        for lineno, row in enumerate(reader, start=2):
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) != len(cols):
                raise DataError(f"line {lineno} has {len(row)} cells, expected {len(cols)}",
                                source=src, field="row", value=",".join(row))
            vals = []
            for name, cell in zip(cols, row):
                try:
                    v = float(cell)
                except ValueError:
                    raise DataError(f"not a number on line {lineno}", source=src,
                                    field=name, value=cell.strip()) from None
                if not math.isfinite(v):
                    raise DataError(f"non-finite value on line {lineno}", source=src,
                                    field=name, value=cell.strip())
                vals.append(v)
            rows.append(vals)
    except (UnicodeDecodeError, csv.Error) as exc:
        raise DataError("not a readable CSV file", source=src, field="row",
                        value=str(exc)) from None
    return np.array(rows, dtype=float).reshape(-1, len(cols))
