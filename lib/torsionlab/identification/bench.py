"""Coupling test-bench simulator (Fig. 2 / Fig. 15) with the twist-dependent stiffness of Eq. 24.

The rig: the input inertia ``J1`` is driven by the actuator torque
``T1(t) = T_mean + T_amp sin φ(t)``; the output flange is held by the
dynamometer (``θ2 = 0``), which reacts the coupling torque ``T2``. The coupling
twist ``δ = θ1 − θ2`` obeys

    J1 δ̈ + c δ̇ + T_c(δ) = T1(t),        T2 = T_c(δ) + c δ̇ ,

with the restoring torque of Eq. 24. Eq. 24 gives the *tangent* stiffness
``K_c(θ) = dT_c/dθ = 1/q1 + θ²/q2`` (the ``o(θ⁴)`` term dropped), so

    T_c(θ) = θ/q1 + θ³/(3 q2).

Interpretation (assumed, the paper does not say): ``K_c`` is the tangent
stiffness, not the secant ``T_c/θ``; with the secant reading the cubic would be
``θ³/q2`` and the tangent stiffness ``1/q1 + 3θ²/q2``. ``1/q1`` is the coupling's
static stiffness ``k_cs`` (:class:`~torsionlab.components.coupling.GeislingerCoupling`).
The frequency dependence of Eq. 1 is *not* modelled in the time domain (a
causal time-domain realisation needs internal states); the damping is the
viscous equivalent of Eq. 2 at resonance, ``c = κ K_t/ω₀`` (``c_c = κ k_c/ω_G`` at
``ω_G = ω₀``, with the tangent stiffness ``K_t`` at the mean twist), hence a
damping ratio ``ζ = c/(2 J1 ω₀) = κ/2``.

Oscillation about the mean twist ``δ̄`` (``T_c(δ̄) = T_mean``), ``x = δ − δ̄``,
per unit inertia::

    ẍ + 2μẋ + ω₀² x + α₂ x² + α₃ x³ = (T_amp/J1) sin φ,
    ω₀² = K_t/J1,  α₂ = δ̄/(q2 J1),  α₃ = 1/(3 q2 J1),  μ = c/(2 J1).

The quadratic term shifts the backbone like a cubic of coefficient
``α_eff = α₃ − 10 α₂²/(9 ω₀²)`` (second-order multiple scales / Lindstedt;
checked in the tests against the time-integrated response): that is the cubic a
one-term Duffing fit sees.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.integrate import odeint, solve_ivp
from scipy.optimize import brentq

from ..components.coupling import GeislingerCoupling
from ..errors import DataError

__all__ = ["TwistCoupling", "BenchRig", "SweepSpec", "stepped_frequencies",
           "simulate_sweep", "duffing_truth", "add_sensor_noise", "write_raw_csv",
           "write_amplitude_csv", "load_rig_spec"]


@dataclass(frozen=True)
class TwistCoupling:
    """Geislinger coupling with the twist-dependent tangent stiffness of Eq. 24.

    Parameters
    ----------
    coupling : GeislingerCoupling
        Supplies ``k_cs = 1/q1`` [N·m/rad], ``T_KN`` [N·m] and the damping factor
        κ (given, or Eq. 2 at the working torque ``T0``).
    inv_q2 : float
        ``1/q2`` of Eq. 24 [N·m/rad³]; positive hardening, negative softening,
        0 linear.
    """

    coupling: GeislingerCoupling
    inv_q2: float = 0.0

    @property
    def q1(self) -> float:
        """Eq. 24 ``q1 = 1/k_cs`` [rad/(N·m)]."""
        return 1.0 / self.coupling.k_cs

    @property
    def q2(self) -> float:
        """Eq. 24 ``q2`` [rad³/(N·m)] (``inf`` for a linear coupling)."""
        return math.inf if self.inv_q2 == 0 else 1.0 / self.inv_q2

    def tangent_stiffness(self, theta):
        """``K_c(θ) = 1/q1 + θ²/q2``, Eq. 24 [N·m/rad]."""
        th = np.asarray(theta, dtype=float)
        return self.coupling.k_cs + self.inv_q2 * th * th

    def torque(self, theta):
        """Restoring torque ``T_c(θ) = θ/q1 + θ³/(3 q2)`` [N·m] (integral of Eq. 24)."""
        th = np.asarray(theta, dtype=float)
        return self.coupling.k_cs * th + self.inv_q2 * th ** 3 / 3.0

    def mean_twist(self, T_mean: float) -> float:
        """Static twist ``δ̄`` with ``T_c(δ̄) = T_mean`` [rad]."""
        k = self.coupling.k_cs
        if T_mean == 0:
            return 0.0
        guess = T_mean / k
        hi = 4 * abs(guess) + 1e-12
        f = lambda th: float(self.torque(th)) - T_mean  # noqa: E731
        lo_b, hi_b = (0.0, math.copysign(hi, T_mean))
        for _ in range(60):
            if f(lo_b) * f(hi_b) <= 0:
                break
            hi_b *= 2
        else:  # pragma: no cover - softening coupling beyond its peak torque
            raise DataError("softening coupling cannot carry the mean torque",
                            field="T_mean", value=T_mean)
        th = brentq(f, min(lo_b, hi_b), max(lo_b, hi_b), xtol=1e-16, rtol=1e-14)
        if self.tangent_stiffness(th) <= 0:
            raise DataError("tangent stiffness at the mean twist is not positive",
                            field="T_mean", value=T_mean)
        return th


@dataclass(frozen=True)
class BenchRig:
    """Coupling rig: input inertia driven by the actuator, output held (Fig. 2 / Fig. 15).

    Parameters
    ----------
    J1 : float
        Input-side inertia [kg·m²] (effective inertia of the twist coordinate).
    coupling : TwistCoupling
        The coupling under test.
    T_mean, T_amp : float
        Mean actuator torque and its fluctuation amplitude [N·m].
    """

    J1: float
    coupling: TwistCoupling
    T_mean: float
    T_amp: float

    @property
    def kappa(self) -> float:
        """Damping factor κ: given, else Eq. 2 at ``T0 = T_mean``."""
        c = self.coupling.coupling
        if c.kappa is not None:
            return float(c.kappa)
        return float(GeislingerCoupling(c.k_cs, c.omega_c0, c.T_KN, self.T_mean).damping_factor)

    @property
    def mean_twist(self) -> float:
        """δ̄ [rad]."""
        return self.coupling.mean_twist(self.T_mean)

    @property
    def tangent_stiffness(self) -> float:
        """K_t = K_c(δ̄) [N·m/rad]."""
        return float(self.coupling.tangent_stiffness(self.mean_twist))

    @property
    def omega0(self) -> float:
        """ω₀ = sqrt(K_t/J1) [rad/s]."""
        return math.sqrt(self.tangent_stiffness / self.J1)

    @property
    def damping(self) -> float:
        """Viscous equivalent of Eq. 2 at resonance, ``c = κ K_t/ω₀`` [N·m·s/rad]."""
        return self.kappa * self.tangent_stiffness / self.omega0


def duffing_truth(rig: BenchRig) -> dict:
    """Equivalent Duffing parameters of the oscillation about the mean twist.

    Returns a dict with the coupling's own parameters and, per unit inertia,
    ``omega0_rad_s``, ``mu_per_s``, ``damping_ratio``, ``alpha2``, ``alpha3``,
    ``alpha`` (= α_eff = α₃ − 10α₂²/(9ω₀²)), ``forcing`` (= T_amp/J1) and
    ``tangent_stiffness_Nm_per_rad``, ``damping_Nms_per_rad``,
    ``mean_twist_rad``.
    """
    d = rig.mean_twist
    w0 = rig.omega0
    a2 = d * rig.coupling.inv_q2 / rig.J1
    a3 = rig.coupling.inv_q2 / (3 * rig.J1)
    mu = rig.damping / (2 * rig.J1)
    c = rig.coupling.coupling
    return {
        "J1_kgm2": rig.J1, "T_mean_Nm": rig.T_mean, "T_amp_Nm": rig.T_amp,
        "k_cs_Nm_per_rad": c.k_cs, "q1_rad_per_Nm": rig.coupling.q1,
        "inv_q2_Nm_per_rad3": rig.coupling.inv_q2, "T_KN_Nm": c.T_KN, "kappa": rig.kappa,
        "mean_twist_rad": d,
        "tangent_stiffness_Nm_per_rad": rig.tangent_stiffness,
        "damping_Nms_per_rad": rig.damping,
        "omega0_rad_s": w0, "natural_frequency_hz": w0 / (2 * math.pi),
        "mu_per_s": mu, "damping_ratio": mu / w0,
        "alpha2": a2, "alpha3": a3, "alpha": a3 - 10 * a2 ** 2 / (9 * w0 ** 2),
        "forcing": rig.T_amp / rig.J1,
    }


@dataclass(frozen=True)
class SweepSpec:
    """Excitation schedule.

    Parameters
    ----------
    kind : {"stepped", "continuous"}
    frequencies_hz : array_like
        Stepped: the step frequencies in the order applied. Continuous: the
        start and stop frequency (a linear sweep; a descending pair sweeps down).
    settle_s : float
        Stepped: minimum dwell per step [s] (the transient decays during it).
    min_periods : float
        Stepped: each step lasts at least ``settle_s + min_periods/f``... see
        :func:`step_durations`.
    rate_hz_per_s : float
        Continuous: sweep rate [Hz/s].
    """

    kind: str
    frequencies_hz: tuple
    settle_s: float = 2.0
    min_periods: float = 8.0
    rate_hz_per_s: float = 0.5

    def durations(self) -> np.ndarray:
        """Step durations ``max(2·settle_s, settle_s + min_periods/f)`` [s] (stepped)."""
        f = np.asarray(self.frequencies_hz, float)
        return np.maximum(2 * self.settle_s, self.settle_s + self.min_periods / f)


def stepped_frequencies(f_min: float, f_max: float, n_coarse: int, f_centre: float,
                        half_width: float, n_fine: int, descending: bool = False) -> np.ndarray:
    """Step frequencies: a geometric grid over ``[f_min, f_max]`` plus a fine linear grid
    ``f_centre ± half_width`` (a tester refines the grid around the resonance) [Hz]."""
    coarse = np.geomspace(f_min, f_max, n_coarse)
    fine = np.linspace(f_centre - half_width, f_centre + half_width, n_fine)
    coarse = coarse[np.abs(coarse - f_centre) > half_width]
    f = np.unique(np.round(np.concatenate([coarse, fine]), 6))
    return f[::-1] if descending else f


def _phase_law(spec: SweepSpec):
    """Return (t_end, phase(t), freq(t), step boundaries)."""
    if spec.kind == "stepped":
        f = np.asarray(spec.frequencies_hz, float)
        dur = spec.durations()
        t_b = np.concatenate([[0.0], np.cumsum(dur)])
        ph_b = np.concatenate([[0.0], np.cumsum(2 * np.pi * f * dur)])

        def phase(t):
            k = np.clip(np.searchsorted(t_b, t, side="right") - 1, 0, len(f) - 1)
            return ph_b[k] + 2 * np.pi * f[k] * (t - t_b[k])

        def freq(t):
            k = np.clip(np.searchsorted(t_b, t, side="right") - 1, 0, len(f) - 1)
            return f[k]
        return float(t_b[-1]), phase, freq, t_b
    if spec.kind == "continuous":
        f0, f1 = (float(x) for x in spec.frequencies_hz)
        r = math.copysign(spec.rate_hz_per_s, f1 - f0)
        t_end = abs(f1 - f0) / spec.rate_hz_per_s
        return (t_end, lambda t: 2 * np.pi * (f0 * t + 0.5 * r * t * t),
                lambda t: f0 + r * t, np.array([0.0, t_end]))
    raise DataError("unknown sweep kind", field="kind", value=spec.kind)


def simulate_sweep(rig: BenchRig, spec: SweepSpec, fs: float, rtol: float = 1e-8,
                   integrator: str = "dop853"):
    """Integrate the rig through a sine sweep.

    Parameters
    ----------
    rig : BenchRig
    spec : SweepSpec
    fs : float
        Sampling rate of the returned record [Hz].
    rtol : float
        Relative tolerance of the integrator.
    integrator : {"dop853", "lsoda"}
        ``"dop853"`` (default; ``scipy.integrate.solve_ivp``, the generator of the shipped bench
        data) or ``"lsoda"`` (``scipy.integrate.odeint``, the same tolerances and maximum step;
        ≈ 5× less Python overhead per step; the extracted amplitudes of the two agree to ~1e-6,
        ``tests/test_identification_physics.py``).

    Returns
    -------
    dict of numpy arrays
        ``time_s, theta1_rad, torque1_Nm, theta2_rad, torque2_Nm`` (noise-free)
        and ``frequency_hz`` (the applied excitation frequency).
    """
    if integrator not in ("dop853", "lsoda"):
        raise DataError("unknown integrator; use dop853 or lsoda", field="integrator", value=integrator)
    t_end, phase, freq, t_b = _phase_law(spec)
    t = np.arange(0.0, t_end, 1.0 / fs)
    J, c, Tm, Ta = rig.J1, rig.damping, rig.T_mean, rig.T_amp
    k1, k3 = rig.coupling.coupling.k_cs, rig.coupling.inv_q2 / 3.0
    d0 = rig.mean_twist
    scale = max(abs(d0), Ta / rig.tangent_stiffness)
    y = np.array([d0, 0.0])
    out = np.empty((len(t), 2))
    # integrate piecewise (one piece per step, or 1-s pieces for a continuous sweep);
    # in each piece the phase is ph_a + 2π (f_a s + r s²/2), s = t − a
    if spec.kind == "continuous":
        t_b = np.append(np.arange(0.0, t_end, 1.0), t_end)
        f0, f1 = (float(x) for x in spec.frequencies_hz)
        rate = math.copysign(spec.rate_hz_per_s, f1 - f0)
    else:
        rate = 0.0
    for a, b in zip(t_b[:-1], t_b[1:]):
        sel = (t >= a) & (t < b)
        ph_a = float(phase(np.array([a]))[0])
        f_a = float(freq(np.array([a]))[0])
        wmax = 2 * np.pi * max(f_a, f_a + rate * (b - a), rig.omega0 / (2 * np.pi))
        w_a, w_r = 2 * np.pi * f_a, np.pi * rate

        # Python floats (tolist) and bound locals: the integrators call this ~10⁵–10⁶
        # times; float64 scalars cost 3× more per call for the same IEEE arithmetic
        def rhs(tt, yy, a=a, ph_a=ph_a, w_a=w_a, w_r=w_r, Tm=Tm, Ta=Ta, k1=k1, k3=k3, c=c,
                J=J, sin=math.sin):
            d, v = yy.tolist()
            s = tt - a
            T1 = Tm + Ta * sin(ph_a + w_a * s + w_r * s * s)
            return (v, (T1 - k1 * d - k3 * d * d * d - c * v) / J)

        atol = [1e-9 * scale, 1e-9 * scale * wmax]
        if integrator == "lsoda":
            t_ev = np.concatenate([[a], t[sel], [b]])
            sol, info = odeint(rhs, y, t_ev, tfirst=True, rtol=rtol, atol=atol,
                               hmax=0.25 * 2 * np.pi / wmax, full_output=True)
            if info["message"] != "Integration successful.":  # pragma: no cover
                raise RuntimeError(f"bench integration failed: {info['message']}")
            out[sel] = sol[1:-1]
            y = sol[-1]
            continue
        t_ev = np.append(t[sel], b)
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", t_eval=t_ev, rtol=rtol,
                        atol=atol, max_step=0.25 * 2 * np.pi / wmax)
        if not sol.success:  # pragma: no cover
            raise RuntimeError(f"bench integration failed: {sol.message}")
        out[sel] = sol.y[:, :-1].T
        y = sol.y[:, -1]
    d, v = out[:, 0], out[:, 1]
    T1 = Tm + Ta * np.sin(phase(t))
    T2 = k1 * d + k3 * d ** 3 + c * v
    return {"time_s": t, "theta1_rad": d.copy(), "torque1_Nm": T1,
            "theta2_rad": np.zeros_like(t), "torque2_Nm": T2, "frequency_hz": freq(t)}


def add_sensor_noise(record: dict, rng: np.random.Generator, angle_std: float,
                     torque_std: float) -> dict:
    """Gaussian sensor noise on both angles [rad] and both torques [N·m]."""
    out = dict(record)
    n = len(record["time_s"])
    for key, std in (("theta1_rad", angle_std), ("theta2_rad", angle_std),
                     ("torque1_Nm", torque_std), ("torque2_Nm", torque_std)):
        out[key] = record[key] + rng.normal(0.0, std, n)
    return out


RAW_COLUMNS = ("time_s", "theta1_rad", "torque1_Nm", "theta2_rad", "torque2_Nm")


def write_raw_csv(path, record: dict) -> Path:
    """Write a raw time series in the DESIGN.md format."""
    path = Path(path)
    arr = np.column_stack([record[k] for k in RAW_COLUMNS])
    np.savetxt(path, arr, delimiter=",", header=",".join(RAW_COLUMNS), comments="",
               fmt=["%.6f", "%.6e", "%.3f", "%.3e", "%.3f"])
    return path


def write_amplitude_csv(path, frequency_hz, amplitude_rad) -> Path:
    """Write amplitude–frequency points ``frequency_hz,amplitude_rad`` in measured order."""
    path = Path(path)
    np.savetxt(path, np.column_stack([frequency_hz, amplitude_rad]), delimiter=",",
               header="frequency_hz,amplitude_rad", comments="", fmt=["%.6f", "%.6e"])
    return path


def load_rig_spec(spec: dict) -> BenchRig:
    """Build a :class:`BenchRig` from a data-file mapping.

    Keys: ``J1_kgm2``, ``k_cs_Nm_per_rad``, ``omega_c0_rad_s``, ``T_KN_Nm``,
    ``inv_q2_Nm_per_rad3``, ``kappa`` (``null`` → Eq. 2), ``T_mean_Nm``, ``T_amp_Nm``.
    """
    try:
        cpl = GeislingerCoupling(k_cs=float(spec["k_cs_Nm_per_rad"]),
                                 omega_c0=float(spec["omega_c0_rad_s"]),
                                 T_KN=float(spec["T_KN_Nm"]), T0=float(spec["T_mean_Nm"]),
                                 kappa=None if spec.get("kappa") is None else float(spec["kappa"]))
        return BenchRig(J1=float(spec["J1_kgm2"]),
                        coupling=TwistCoupling(cpl, float(spec.get("inv_q2_Nm_per_rad3", 0.0))),
                        T_mean=float(spec["T_mean_Nm"]), T_amp=float(spec["T_amp_Nm"]))
    except KeyError as exc:
        raise DataError("rig specification lacks a key", field=str(exc.args[0])) from None


def truth_json(path, rig: BenchRig, extra: dict | None = None) -> Path:
    """Write the truth JSON beside a data set."""
    payload = duffing_truth(rig)
    if extra:
        payload.update(extra)
    Path(path).write_text(json.dumps(payload, indent=2) + "\n")
    return Path(path)
