"""Steady-state forced response to the engine orders, Eq. 7 by the system matrix method.

For every engine speed ``n`` (crank speed ``Ω = 2πn/60``) and order ``k`` the
harmonic balance of Eq. 7 at ``ω = kΩ`` is

    ``Z(ω) q_k = f_k,   Z(ω) = Σ_e z_e(ω) b_e b_eᵀ − ω² J``                  (7')

with ``z_e = k_e + iω c_e`` and, for the Geislinger coupling,
``z_c = k_c(ω)(1 + iκ)`` (Eq. 1, and Eq. 2 with the working torque ``T0`` of
the coupling from the engine mean torque at that speed and load). All
``n_speeds × n_orders`` systems are solved by batched ``numpy.linalg.solve``.

Outputs, per speed and order (complex amplitudes, ``x(t) = Re Σ x_k e^{ikΩt}``):

* node angles ``θ = T q`` [rad], each node in its own rotation;
* element loads ``z_e(ω) b_eᵀ q``: torque [N·m] of torsional elements (the
  total spring + damper torque the element transmits), force along the line
  of action [N] of a flexible mesh, whose torque on its driving gear is the
  force times that gear's base radius;
* additional torsional stress ``τ = T/W_p`` [Pa] of every element with a
  polar section modulus (from its diameters, see ``components.shaft``).

Synthesis over orders (:meth:`ForcedResponse.synthesize`): ``"peak"`` is the
phase-correct maximum of ``|Re Σ_k x_k e^{ikα}|`` over the 720° cycle,
``"sum"`` the sum of amplitudes ``Σ_k |x_k|`` (an upper bound of the peak).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..errors import DataError, ModelError
from . import _core
from ._core import RPM

__all__ = ["ForcedResponse", "forced_response", "mesh_excitation", "solve_batched",
           "synthesize", "SYNTHESES", "excitation_response", "single_frequency_response", "common_cycle"]

SYNTHESES = ("peak", "sum")


def solve_batched(system, omega, z, force, chunk: int | None = None) -> np.ndarray:
    """Solve ``Z(ω) q = f`` with given complex element stiffnesses, point by point.

    ``Z`` is assembled by scatter of the rank-1 element contributions
    (:class:`torsionlab.frf.DynamicStiffness`) and solved in blocks of
    frequencies sized to the cache (:func:`torsionlab.frf.solve_direct`).

    Parameters
    ----------
    system : System
    omega : ndarray, shape S
        Angular frequencies [rad/s].
    z : ndarray, complex, shape S + (n_elements,)
        Element complex stiffnesses at each point.
    force : ndarray, complex, shape S + (n_dof,)
    chunk : int, optional
        Frequencies per block.

    Returns
    -------
    ndarray, complex, shape S + (n_dof,)
    """
    from ..frf import solve_direct
    from ..sparse import SPARSE_MIN_DOF, solve_sparse
    w = np.asarray(omega, dtype=float)
    shape = w.shape
    n = system.n_dof
    wf = w.reshape(-1)
    zf = np.asarray(z).reshape(wf.size, -1)
    ff = np.broadcast_to(np.asarray(force, complex), shape + (n,)).reshape(wf.size, n)
    if n >= SPARSE_MIN_DOF:  # large trains: one sparse LU per point
        return solve_sparse(system, wf, zf, ff).reshape(shape + (n,))
    return solve_direct(system.B, system.J, wf, zf, ff, chunk).reshape(shape + (n,))


def _cycle_grid(orders, cycle_rev: float = 2.0) -> int:
    """Samples per cycle of ``cycle_rev`` revolutions (720° = 2) resolving the highest order
    with ≥ 16 points per period."""
    kmax = float(np.max(orders))
    n = int(2 ** np.ceil(np.log2(max(64.0, 16.0 * cycle_rev * kmax))))
    return n


def common_cycle(orders, max_revolutions: int = 64) -> float | None:
    """Smallest whole number of revolutions ``C`` with every ``k·C`` an integer (the period of
    ``Re Σ x_k e^{ikα}``), 2 for the half orders of a four-stroke engine; ``None`` when no
    ``C ≤ max_revolutions`` exists (orders through non-trivial gear ratios)."""
    from fractions import Fraction
    from math import lcm
    dens = []
    for k in np.asarray(orders, float):
        f = Fraction(float(k)).limit_denominator(max_revolutions)
        if abs(float(f) - k) > 1e-9 * max(1.0, abs(k)):
            return None
        dens.append(f.denominator)
    c = lcm(*dens) if dens else 1
    if c == 1:  # whole orders: keep the 720° cycle
        c = 2
    return float(c) if c <= max_revolutions else None


def synthesize(x, orders, method: str = "peak", block: int = 8, cycle_rev: float | None = None) -> np.ndarray:
    """Combine order amplitudes into one value per speed and location.

    Parameters
    ----------
    x : ndarray, complex, shape (n_speeds, n_orders, n_loc)
        Complex amplitudes of each order, ``x(α) = Re Σ_k x_k e^{ikα}``.
    orders : ndarray, shape (n_orders,)
        Orders (multiples of the crank speed; the cycle is 720°).
    method : {"peak", "sum"}
        ``"peak"``: max over the cycle of ``|x(α)|``, phase-correct (sampled on
        a grid of ≥ 16 points per period of the highest order, refined by
        Newton steps on ``x'(α) = 0``); ``"sum"``: ``Σ_k |x_k|``.
    cycle_rev : float, optional
        Revolutions of the cycle (default :func:`common_cycle`: 2 for the half
        orders of a four-stroke engine). When the orders have no common period
        within 64 revolutions (orders through gear ratios) the peak is the sum
        of amplitudes: by Kronecker's theorem ``sup_t |Σ x_k cos(ω_k t + φ_k)| = Σ |x_k|``
        for rationally independent frequencies.

    Returns
    -------
    ndarray, shape (n_speeds, n_loc)
    """
    x = np.asarray(x)
    k = np.asarray(orders, dtype=float)
    if method == "sum":
        return np.abs(x).sum(axis=1)
    if method != "peak":
        raise DataError(f"unknown synthesis; use one of {', '.join(SYNTHESES)}", field="synthesis",
                        value=method)
    cyc = common_cycle(k) if cycle_rev is None else float(cycle_rev)
    if cyc is None:
        return np.abs(x).sum(axis=1)
    N = _cycle_grid(k, cyc)
    alpha = 2.0 * np.pi * cyc * np.arange(N) / N
    E = np.exp(1j * np.outer(k, alpha))  # (o, N)
    # the cycle matrix's parts as contiguous (N, o) arrays: BLAS reads them directly (the
    # transposed views of the complex E were copied in every product; the same values)
    ErT, EiT = np.ascontiguousarray(E.real.T), np.ascontiguousarray(E.imag.T)
    out = np.empty((x.shape[0], x.shape[2]))
    h = 2.0 * np.pi * cyc / N
    ik = 1j * k[None, :, None]
    k2 = -(k[None, :, None] ** 2)
    for a in range(0, x.shape[0], block):  # memory blocks over speeds (the L2 cache)
        # (s, o, m), C order: numpy's elementwise loops round the last bit by memory layout
        # (SIMD or strided), so a contiguous block gives one result for every layout of x
        xb = np.ascontiguousarray(x[a:a + block])
        vals = np.matmul(ErT, xb.real) - np.matmul(EiT, xb.imag)  # Re(E^T x): (s, N, m), BLAS
        av = np.abs(vals)
        j = np.argmax(av, axis=1)                             # (s, m)
        a0 = alpha[j]
        ca = a0.copy()
        ikx, k2x = ik * xb, k2 * xb                           # loop invariants of the Newton steps
        for _ in range(4):  # Newton on x'(α) = 0 (vectorised)
            e = np.exp(ik * ca[:, None, :])                   # (s, o, m)
            d1 = np.real(ikx * e).sum(axis=1)
            d2 = np.real(k2x * e).sum(axis=1)
            step = np.where(d2 != 0, -d1 / np.where(d2 != 0, d2, 1.0), 0.0)
            ca = ca + np.clip(step, -h, h)
        e = np.exp(ik * ca[:, None, :])
        refined = np.abs(np.real(xb * e).sum(axis=1))
        out[a:a + block] = np.maximum(refined, np.take_along_axis(av, j[:, None, :], axis=1)[:, 0])
    return out


@dataclass(frozen=True)
class ForcedResponse:
    """Steady-state response of one gear to a set of orders over a speed range.

    Attributes
    ----------
    system : System
    speed_rpm : ndarray, shape (n_speeds,)
        Engine (input node) speed [r/min].
    orders : ndarray, shape (n_orders,)
        Orders of the engine speed.
    q : ndarray, complex, shape (n_speeds, n_orders, n_dof)
        Reduced complex amplitudes.
    z : ndarray, complex, shape (n_speeds, n_orders, n_elements)
        Element complex stiffnesses used (coupling at each frequency, Eq. 1–2).
    working_torque : ndarray, shape (n_speeds,)
        Coupling working torque T0 [N·m] (Eq. 2).
    kappa : ndarray, shape (n_speeds,)
        Coupling damping factor κ (Eq. 2).
    coupling_stiffness : float or None
        Static coupling stiffness k_cs [N·m/rad] used (None: the model's).
    load_offset : ndarray, complex, optional
        Added to element loads (the ``−k e`` term of a displacement-excited mesh).
    label : str
        What drives the response (``"engine"``, ``"mesh M1"``).
    """

    system: object
    speed_rpm: np.ndarray
    orders: np.ndarray
    q: np.ndarray
    z: np.ndarray
    working_torque: np.ndarray
    kappa: np.ndarray
    coupling_stiffness: float | None = None
    load_offset: np.ndarray | None = None
    label: str = "engine"
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    # ----------------------------------------------------------------- sizes
    @property
    def omega(self) -> np.ndarray:
        """Excitation angular frequency ``kΩ`` [rad/s], shape (n_speeds, n_orders)."""
        return np.outer(self.speed_rpm * RPM, self.orders)

    @property
    def frequency_hz(self) -> np.ndarray:
        """Excitation frequency [Hz], shape (n_speeds, n_orders)."""
        return self.omega / (2 * np.pi)

    @property
    def node_names(self) -> list:
        return list(self.system.node_names)

    @property
    def element_names(self) -> list:
        return list(self.system.element_names)

    # ------------------------------------------------------------ quantities
    @property
    def node_angle(self) -> np.ndarray:
        """Complex node angle amplitudes [rad], shape (n_speeds, n_orders, n_nodes)."""
        return self.q @ self.system.T.T

    @property
    def element_deflection(self) -> np.ndarray:
        """``b_eᵀ q`` [rad, or m for a mesh], shape (n_speeds, n_orders, n_elements)."""
        return self.q @ self.system.B.T

    @property
    def element_load(self) -> np.ndarray:
        """Element torque [N·m] (force [N] for a mesh), shape (n_speeds, n_orders, n_elements)."""
        load = self.z * self.element_deflection
        if self.load_offset is not None:
            load = load + self.load_offset
        return load

    @property
    def torque_arm(self) -> np.ndarray:
        """Per element: 1 for torsional elements, the driving gear's base radius [m] for a mesh."""
        return np.array([abs(e.coeffs[0]) if e.type == "gear_pair" else 1.0
                         for e in self.system.elements])

    @property
    def is_mesh(self) -> np.ndarray:
        return np.array([e.type == "gear_pair" for e in self.system.elements], bool)

    @property
    def element_torque(self) -> np.ndarray:
        """Element torque [N·m]; for a mesh the torque on its driving ('from') gear."""
        return self.element_load * self.torque_arm

    @property
    def stress_elements(self) -> list:
        """Names of the elements with a polar section modulus (stress is reported)."""
        wp = self.system.section_modulus
        return [n for n, w in zip(self.element_names, wp) if np.isfinite(w)]

    @property
    def stress(self) -> np.ndarray:
        """Additional torsional stress ``τ = T/W_p`` [Pa], shape (n_speeds, n_orders, n_stress)."""
        wp = self.system.section_modulus
        m = np.isfinite(wp)
        return self.element_torque[..., m] / wp[m]

    def quantity(self, name: str):
        """``(values (n_s, n_o, n_loc), location names, unit column)`` of ``stress``,
        ``torque``, ``angle`` or ``force`` (meshes only).

        The values are computed once per response and kept (read-only: a caller that needs to
        change them takes a copy); the maxima, tables and plots of a response ask for the same
        quantity many times."""
        key = ("quantity", name)
        hit = self._cache.get(key)
        if hit is None:
            if name == "stress":
                x, locs, unit = self.stress, self.stress_elements, "stress_Pa"
            elif name == "torque":
                x, locs, unit = self.element_torque, self.element_names, "torque_Nm"
            elif name == "angle":
                x, locs, unit = self.node_angle, self.node_names, "angle_rad"
            elif name == "force":
                m = self.is_mesh
                x, locs, unit = (self.element_load[..., m],
                                 [n for n, x in zip(self.element_names, m) if x], "force_N")
            else:
                raise DataError("unknown quantity; use stress, torque, angle or force",
                                field="quantity", value=name)
            x.setflags(write=False)
            hit = self._cache[key] = (x, tuple(locs), unit)
        x, locs, unit = hit
        return x, list(locs), unit

    # ------------------------------------------------------------- synthesis
    def synthesize(self, name: str = "stress", method: str = "peak") -> np.ndarray:
        """Quantity ``name`` combined over orders, shape (n_speeds, n_loc) (see :func:`synthesize`)."""
        key = (name, method)
        if key not in self._cache:
            x, _, _ = self.quantity(name)
            self._cache[key] = synthesize(x, self.orders, method)
        return self._cache[key]

    def order_table(self, name: str = "stress") -> pd.DataFrame:
        """Tidy amplitudes per order: ``speed_rpm, order, frequency_hz, location, <unit>``."""
        x, locs, unit = self.quantity(name)
        ns, no, nl = x.shape
        return pd.DataFrame({
            "speed_rpm": np.repeat(self.speed_rpm, no * nl),
            "order": np.tile(np.repeat(self.orders, nl), ns),
            "frequency_hz": np.repeat(self.frequency_hz.ravel(), nl),
            "location": np.tile(np.asarray(locs, dtype=object), ns * no),
            unit: np.abs(x).ravel(),
        })

    def to_frame(self, method: str = "peak") -> pd.DataFrame:
        """Synthesised values per speed and location.

        Columns: ``speed_rpm``, ``location``, ``kind`` (``element``/``node``),
        ``torque_Nm``, ``stress_Pa`` (NaN without W_p), ``angle_rad`` (nodes),
        and the same with the suffix ``_sum`` for the sum of amplitudes when
        ``method="peak"``.
        """
        frames = []
        methods = [method] + (["sum"] if method == "peak" else [])
        ns = self.speed_rpm.size
        el = self.element_names
        wp = self.system.section_modulus
        has = np.isfinite(wp)
        d = {"speed_rpm": np.repeat(self.speed_rpm, len(el)),
             "location": np.tile(np.asarray(el, dtype=object), ns), "kind": "element"}
        for m in methods:
            suf = "" if m == method else "_sum"
            t = self.synthesize("torque", m)
            s = np.full(t.shape, np.nan)
            s[:, has] = self.synthesize("stress", m)
            d["torque_Nm" + suf] = t.ravel()
            d["stress_Pa" + suf] = s.ravel()
            d["angle_rad" + suf] = np.nan
        frames.append(pd.DataFrame(d))
        nn = self.node_names
        d = {"speed_rpm": np.repeat(self.speed_rpm, len(nn)),
             "location": np.tile(np.asarray(nn, dtype=object), ns), "kind": "node"}
        for m in methods:
            suf = "" if m == method else "_sum"
            d["torque_Nm" + suf] = np.nan
            d["stress_Pa" + suf] = np.nan
            d["angle_rad" + suf] = self.synthesize("angle", m).ravel()
        frames.append(pd.DataFrame(d))
        return pd.concat(frames, ignore_index=True)

    def maxima(self, name: str = "stress", method: str = "peak") -> pd.DataFrame:
        """Per location: the maximum over the speed range, its speed, and the dominant order there."""
        x, locs, unit = self.quantity(name)
        v = self.synthesize(name, method)
        i = np.argmax(v, axis=0)
        cols = np.arange(len(locs))
        dom = np.argmax(np.abs(x[i, :, cols]), axis=1)
        return pd.DataFrame({"location": locs, f"max_{unit}": v[i, cols],
                             "speed_rpm": self.speed_rpm[i], "dominant_order": self.orders[dom]})

    # ------------------------------------------------------------ resonances
    def resonance_table(self, name: str = "stress", threshold: float = 0.05) -> pd.DataFrame:
        """Resonance peaks per order: speed, order, mode, amplitude, half-power band.

        For each order the curve ``max over locations of |x_k|`` against speed
        is searched for interior local maxima above ``threshold`` times the
        largest single-order amplitude. Each peak is assigned the complex mode
        (coupling frozen at the peak frequency, Eq. 1–2) whose damped natural
        frequency is nearest the excitation frequency ``k n/60``
        (:func:`torsionlab.modal.nearest_damped_mode`); the half-power
        band is where the same curve stays above ``peak/√2`` (linear
        interpolation between speeds).

        Returns
        -------
        pandas.DataFrame
            ``gear, order, speed_rpm, frequency_hz, mode, natural_frequency_hz,
            damping_ratio, location, amplitude, unit, band_lo_hz, band_hi_hz, in_band``.
        """
        from ..modal import nearest_damped_mode
        x, locs, unit = self.quantity(name)
        a = np.abs(x)
        curve = a.max(axis=2)                  # (s, o)
        where = a.argmax(axis=2)
        top = curve.max()
        rows = []
        system = self._system_at_stiffness()
        for j, k in enumerate(self.orders):
            c = curve[:, j]
            pk = np.flatnonzero((c[1:-1] > c[:-2]) & (c[1:-1] >= c[2:])) + 1
            for i in pk:
                if c[i] < threshold * top:
                    continue
                f = k * self.speed_rpm[i] / 60.0
                lo, hi = _half_power(self.speed_rpm, c, i)
                nm = nearest_damped_mode(system, f)
                blo, bhi = lo * k / 60.0, hi * k / 60.0
                rows.append({"gear": self.system.gear.id if self.system.gear else "",
                             "order": float(k), "speed_rpm": float(self.speed_rpm[i]),
                             "frequency_hz": float(f), **nm,
                             "location": locs[where[i, j]], "amplitude": float(c[i]), "unit": unit,
                             "band_lo_hz": blo, "band_hi_hz": bhi,
                             "in_band": bool(blo <= nm["natural_frequency_hz"] <= bhi)})
        cols = ["gear", "order", "speed_rpm", "frequency_hz", "mode", "natural_frequency_hz",
                "damping_ratio", "location", "amplitude", "unit", "band_lo_hz", "band_hi_hz", "in_band"]
        df = pd.DataFrame(rows, columns=cols)
        return df.sort_values("amplitude", ascending=False, ignore_index=True)

    def _system_at_stiffness(self):
        sys_ = self.system
        i = _core.coupling_index(sys_)
        if self.coupling_stiffness is not None and i is not None:
            sys_ = sys_.with_element_stiffness(sys_.elements[i].name, self.coupling_stiffness)
        return sys_


def _half_power(x, c, i):
    """Half-power band ``[lo, hi]`` (in units of ``x``) of the peak ``c[i]`` of curve ``c(x)``."""
    level = c[i] / np.sqrt(2.0)
    lo = x[0]
    for j in range(i, 0, -1):
        if c[j - 1] < level:
            lo = x[j - 1] + (level - c[j - 1]) / (c[j] - c[j - 1]) * (x[j] - x[j - 1])
            break
    hi = x[-1]
    for j in range(i, len(c) - 1):
        if c[j + 1] < level:
            hi = x[j] + (c[j] - level) / (c[j] - c[j + 1]) * (x[j + 1] - x[j])
            break
    return float(lo), float(hi)


def forced_response(system, engine, speed_rpm, orders=None, max_order=None, load: float = 1.0,
                    misfire=None, coupling_stiffness: float | None = None,
                    working_torque=None) -> ForcedResponse:
    """Steady-state response of one gear to the engine orders (Eq. 7, system matrix method).

    Parameters
    ----------
    system : System
        One gear of the power train (``powertrain.for_gear(g)``).
    engine : Engine
        From :func:`torsionlab.excitation.load_engine`; its throws act on the
        model's ``roles.engine_throws`` in the same order.
    speed_rpm : array_like, shape (n_speeds,)
        Engine speeds [r/min] (within the engine's full-load curve).
    orders : array_like, optional
        Orders (multiples of 0.5); or ``max_order`` for 0.5, 1, … max_order.
    load : float
        Fraction of full-load torque, 0…1.
    misfire : optional
        Cylinder(s) without combustion (see ``Engine.throw_torques``).
    coupling_stiffness : float, optional
        Static coupling stiffness k_cs [N·m/rad] instead of the model's.
    working_torque : array_like, optional
        Coupling working torque T0 [N·m] per speed; default: the engine mean
        torque referred to the coupling (:func:`torsionlab.forced._core.working_torque`).

    Returns
    -------
    ForcedResponse
    """
    s = _core.check_speeds(speed_rpm)
    k = _core.order_list(orders, max_order, engine)
    F = _core.engine_forces(system, engine, s, k, load=load, misfire=misfire)
    T0 = (_core.working_torque(system, engine, s, load) if working_torque is None
          else np.broadcast_to(np.asarray(working_torque, float), s.shape).copy())
    kap = _core.coupling_kappa(system, T0)
    w = np.outer(s * RPM, k)
    z = _core.element_z(system, w, kap[:, None], coupling_stiffness)
    q = solve_batched(system, w, z, F)
    return ForcedResponse(system, s, k, q, z, T0, kap, coupling_stiffness)


def mesh_excitation(system, mesh: str, speed_rpm, error_amplitude: float | None = None,
                    pair=None, mesh_stiffness: float | None = None, teeth: float | None = None,
                    phase: float = 0.0, coupling_stiffness: float | None = None,
                    working_torque=None) -> ForcedResponse:
    """Response to the transmission error of a flexible mesh at mesh frequency (Eq. 4).

    ``e_g(t) = e_r sin(ω_g t + φ_g)`` with ``ω_g = z₁ Ω₁`` (``Ω₁`` the driving
    gear's speed) acts as a displacement across the mesh spring: the generalised
    force is ``b k e_g`` (force ``k e_r`` along the line of action), complex
    amplitude ``b k e_r e^{i(φ_g − π/2)}``. The mesh load reported for this
    mesh is the dynamic mesh force ``z δ − k e``.

    Parameters
    ----------
    system : System
    mesh : str
        Name of a flexible ``gear_pair`` element active in this gear.
    speed_rpm : array_like
        Engine speeds [r/min].
    error_amplitude : float, optional
        ``e_r`` [m]; default from ``pair``.
    pair : GearPair, optional
        From :func:`torsionlab.excitation.mesh.load_gear_pair`: supplies e_r,
        φ_g, z₁ and, if ``mesh_stiffness`` is not given, nothing else (the
        model's mesh stiffness is used, so excitation and model agree).
    mesh_stiffness : float, optional
        k [N/m] of the excitation force; default: the element's stiffness.
    teeth : float, optional
        Teeth of the driving gear; default ``teeth_from`` of the element or ``pair.z1``.
    phase : float
        φ_g [rad] (used when no ``pair`` is given).
    coupling_stiffness, working_torque
        As in :func:`forced_response` (T0 default: the model's, the engine being absent).

    Returns
    -------
    ForcedResponse
        With one "order": ``z₁ · |Ω₁/Ω|`` per engine revolution.
    """
    s = _core.check_speeds(speed_rpm)
    i = system.element_index(mesh)
    el = system.elements[i]
    if el.type != "gear_pair":
        raise ModelError("not a flexible gear mesh", source=system.powertrain.source,
                         field="mesh", value=mesh)
    if pair is not None:
        error_amplitude = pair.error_amplitude if error_amplitude is None else error_amplitude
        phase = pair.phase
        teeth = teeth if teeth is not None else pair.z1
    if teeth is None:
        teeth = el.meta.get("teeth_from")
    if teeth is None:
        raise ModelError("mesh needs teeth_from (or give teeth)", source=system.powertrain.source,
                         field=f"{mesh}.teeth_from")
    if error_amplitude is None or not error_amplitude > 0:
        raise DataError("transmission error amplitude e_r must be positive", field="error_amplitude",
                        value=error_amplitude)
    k_m = el.stiffness if mesh_stiffness is None else float(mesh_stiffness)
    ratio = abs(_core.speed_ratio(system, el.nodes[0]))
    order = float(teeth) * ratio
    k = np.array([order])
    w = np.outer(s * RPM, k)
    cpl = _core.coupling_index(system)
    T0 = (np.full(s.shape, system.elements[cpl].coupling.T0 if cpl is not None else 0.0)
          if working_torque is None else np.broadcast_to(np.asarray(working_torque, float), s.shape).copy())
    kap = _core.coupling_kappa(system, T0)
    z = _core.element_z(system, w, kap[:, None], coupling_stiffness)
    e_c = error_amplitude * np.exp(1j * (phase - np.pi / 2))
    F = np.broadcast_to(system.B[i] * k_m * e_c, w.shape + (system.n_dof,))
    q = solve_batched(system, w, z, F)
    off = np.zeros(w.shape + (len(system.elements),), complex)
    off[..., i] = -k_m * e_c
    return ForcedResponse(system, s, k, q, z, T0, kap, coupling_stiffness, off, f"mesh {mesh}")


def excitation_response(system, excitation, speed_rpm, coupling_stiffness: float | None = None,
                        working_torque=None) -> ForcedResponse:
    """Steady-state response to a general excitation (the model's ``excitation:`` section).

    Every order source (engine orders, propeller blade-pass orders, single
    harmonics, a measured order table; :mod:`torsionlab.excitation.harmonics`)
    contributes its torque at its node; orders are per revolution of the input
    node and ``speed_rpm`` is the input node's speed. Solved like
    :func:`forced_response` (Eq. 7 per speed and order, frequency-dependent
    elements at each excitation frequency). The coupling's working torque T0
    (Eq. 2) comes from the engine mean torque when an engine source is
    present, else from the model file's coupling data.

    Parameters
    ----------
    system : System
    excitation : Excitation
        From :func:`torsionlab.excitation.harmonics.validate_section` or
        :func:`~torsionlab.excitation.harmonics.model_excitation`.
    speed_rpm : array_like
        Input-node speeds [r/min].
    coupling_stiffness, working_torque
        As in :func:`forced_response`.

    Returns
    -------
    ForcedResponse
        ``label`` ``"excitation"``; frequency sources (fixed frequency) are not
        included (see :func:`single_frequency_response`).
    """
    s = _core.check_speeds(speed_rpm)
    k, F = excitation.forces(system, s)
    if k.size == 0:
        raise DataError("the excitation has no order sources (only fixed-frequency ones)",
                        field="excitation.sources")
    eng = excitation.engine
    cpl = _core.coupling_index(system)
    if working_torque is not None:
        T0 = np.broadcast_to(np.asarray(working_torque, float), s.shape).copy()
    elif eng is not None:
        T0 = _core.working_torque(system, eng, s, excitation.order_sources[0].load
                                  if excitation.order_sources[0].type == "engine" else 1.0)
    else:
        c = system.elements[cpl].coupling if cpl is not None else None
        T0 = np.full(s.shape, c.T0 if c is not None else 0.0)
    kap = _core.coupling_kappa(system, T0)
    w = np.outer(s * RPM, k)
    z = _core.element_z(system, w, kap[:, None], coupling_stiffness)
    q = solve_batched(system, w, z, F)
    return ForcedResponse(system, s, k, q, z, T0, kap, coupling_stiffness, None, "excitation")


def single_frequency_response(system, source, coupling_stiffness: float | None = None) -> dict:
    """Response to one fixed-frequency torque source (``type: frequency``).

    Returns
    -------
    dict
        ``frequency_hz``; ``angle_rad`` (per node), ``torque_Nm`` (per element; for a mesh the
        torque on its driving gear) and ``stress_Pa`` (elements with W_p): complex amplitudes.
    """
    w = np.array([2 * np.pi * source.frequency_hz])
    t = system.T[system.node_index(source.node)]
    f = (source.amplitude[0] * np.exp(1j * source.phase[0])) * t
    T0 = np.zeros(1)
    cpl = _core.coupling_index(system)
    if cpl is not None and system.elements[cpl].coupling is not None:
        T0[:] = system.elements[cpl].coupling.T0
    z = _core.element_z(system, w, _core.coupling_kappa(system, T0), coupling_stiffness)
    q = solve_batched(system, w, z, f[None])[0]
    arm = np.array([abs(e.coeffs[0]) if e.type == "gear_pair" else 1.0 for e in system.elements])
    tq = z[0] * (system.B @ q) * arm
    wp = system.section_modulus
    return {"frequency_hz": float(source.frequency_hz),
            "angle_rad": dict(zip(system.node_names, system.T @ q)),
            "torque_Nm": dict(zip(system.element_names, tq)),
            "stress_Pa": {n: tq[i] / wp[i] for i, n in enumerate(system.element_names) if np.isfinite(wp[i])}}
