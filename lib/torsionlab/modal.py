"""Free vibration: natural frequencies, mass-normalised modes, modal energies (Eq. 8).

``(K − ω_i² J) φ_i = 0`` with ``φ_iᵀ J φ_i = 1`` (the paper's ``A_i = 1``).
Rigid-body modes (ω = 0: a free-free train, or the two halves a torque
converter with ``k_b = 0`` leaves apart) are counted from the rank of the
element directions and reported apart from the flexible modes.

Frequency-dependent elements (the coupling, Eq. 1) enter in two ways:

* :func:`modes` takes every element at one frequency (by default ω = 0, i.e.
  the static stiffness ``k_cs``), the figures' "static" natural frequencies;
* :func:`self_consistent_modes` evaluates ``k_c`` at each mode's own frequency
  by a fixed-point iteration ``ω_i ← ω_i(K(ω_i))``, which is where that mode
  resonates under excitation at ω_i (used for the Campbell diagram).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ._blas import solve_triangular
from .assembly import System
from .errors import TorsionlabError

__all__ = ["ModalResult", "modes", "self_consistent_modes", "rigid_body_count",
           "batched_eigen", "natural_frequency_sweep", "damped_modes", "nearest_damped_mode"]

TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class ModalResult:
    """Natural frequencies and mode shapes of one :class:`~torsionlab.assembly.System`.

    Attributes
    ----------
    system : System
    omega : ndarray, shape (n_modes,)
        Flexible natural angular frequencies [rad/s], ascending.
    shapes_dof : ndarray, shape (n_dof, n_modes)
        Mass-normalised modes in reduced coordinates (``φᵀJφ = 1``).
    rigid_body_modes : int
        Number of rigid-body (zero-frequency) modes.
    rigid_shapes_dof : ndarray, shape (n_dof, rigid_body_modes)
    element_stiffness : ndarray, shape (n_modes, n_elements)
        Element stiffnesses each mode was computed with.
    method : str
        ``"static"`` (all elements at one frequency) or ``"self-consistent"``.
    """

    system: System
    omega: np.ndarray
    shapes_dof: np.ndarray
    rigid_body_modes: int
    rigid_shapes_dof: np.ndarray
    element_stiffness: np.ndarray
    method: str = "static"

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Flexible natural frequencies [Hz]."""
        return self.omega / TWO_PI

    @property
    def shapes(self) -> np.ndarray:
        """Mode shapes at every kept node, shape (n_nodes, n_modes) [rad per √(kg·m²)]."""
        return self.system.T @ self.shapes_dof

    def shape_table(self) -> pd.DataFrame:
        """Mode shapes per node (rows) and mode (columns ``mode 1`` …)."""
        import pandas as pd
        return pd.DataFrame(self.shapes, index=pd.Index(self.system.node_names, name="node"),
                            columns=[f"mode {i + 1}" for i in range(len(self.omega))])

    def kinetic_energy_fractions(self) -> pd.DataFrame:
        """Share of each node in each mode's kinetic energy, ``j_n θ_n²`` (columns sum to 1)."""
        import pandas as pd
        e = self.system.node_inertia[:, None] * self.shapes**2
        return pd.DataFrame(e / e.sum(axis=0), index=pd.Index(self.system.node_names, name="node"),
                            columns=[f"mode {i + 1}" for i in range(len(self.omega))])

    def strain_energy_fractions(self) -> pd.DataFrame:
        """Share of each element in each mode's strain energy, ``k_e (b_eᵀφ)² / ω²``."""
        import pandas as pd
        d = self.system.B @ self.shapes_dof  # (n_el, n_modes)
        e = self.element_stiffness.T * d**2
        tot = e.sum(axis=0)
        return pd.DataFrame(e / np.where(tot > 0, tot, 1.0),
                            index=pd.Index(self.system.element_names, name="element"),
                            columns=[f"mode {i + 1}" for i in range(len(self.omega))])

    def to_dict(self) -> dict:
        """Plain dict (frequencies, rigid count, mass-normalised shapes keyed by node)."""
        names = self.system.node_names
        return {
            "natural_frequencies_hz": self.frequencies_hz.tolist(),
            "rigid_body_modes": int(self.rigid_body_modes),
            "mode_shapes": [dict(zip(names, col.tolist())) for col in self.shapes.T],
        }


def rigid_body_count(system: System, element_stiffness=None) -> int:
    """Number of rigid-body modes: ``n_dof − rank`` of the stiff element directions."""
    k = system.static_stiffness if element_stiffness is None else np.asarray(element_stiffness)
    B = system.B[k > 0]
    if B.shape[0] == 0:
        return system.n_dof
    Bn = B / np.maximum(np.linalg.norm(B, axis=1, keepdims=True), 1e-300)
    s = np.linalg.svd(Bn, compute_uv=False)
    return system.n_dof - int(np.sum(s > 1e-9 * s[0]))


def _normalise_signs(phi: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Make the largest node amplitude of every mode positive (deterministic signs)."""
    nodes = T @ phi
    idx = np.argmax(np.abs(nodes), axis=0)
    s = np.sign(nodes[idx, np.arange(nodes.shape[1])])
    s[s == 0] = 1.0
    return phi * s


def batched_eigen(system: System, element_stiffness: np.ndarray, vectors: bool = True):
    """Eigen-solutions for many sets of element stiffnesses at once.

    Parameters
    ----------
    system : System
    element_stiffness : ndarray, shape (n_cases, n_elements)
        Real element stiffnesses of each case.

    Returns
    -------
    lam : ndarray, shape (n_cases, n_dof)
        Eigenvalues ω² [rad²/s²], ascending (rigid-body ones ≈ 0).
    phi : ndarray, shape (n_cases, n_dof, n_dof)
        Mass-normalised eigenvectors (columns) in reduced coordinates; only
        returned when ``vectors`` is true.

    Notes
    -----
    ``J = L Lᵀ`` (Cholesky) turns ``K φ = λ J φ`` into the standard symmetric
    problem ``(L⁻¹ K L⁻ᵀ) v = λ v``, solved for all cases by one batched
    ``numpy.linalg.eigh``; ``φ = L⁻ᵀ v`` is then J-orthonormal.
    """
    L = np.linalg.cholesky(system.J)
    Linv = solve_triangular(L, np.eye(system.n_dof), lower=True)
    G = system.B @ Linv.T  # (n_el, n_dof): rows b_eᵀ L⁻ᵀ
    k = np.asarray(element_stiffness, float)
    A = (G.T[None, :, :] * k[:, None, :]) @ G  # Σ_e k_e g_e g_eᵀ, one matmul per case
    if not vectors:
        return np.linalg.eigvalsh(A)
    lam, v = np.linalg.eigh(A)
    return lam, Linv.T @ v  # φ = L⁻ᵀ v


def modes(system: System, omega: float = 0.0, element_stiffness=None,
          n_modes: int | None = None) -> ModalResult:
    """Undamped natural frequencies and mass-normalised modes (Eq. 8).

    Parameters
    ----------
    system : System
    omega : float
        Angular frequency [rad/s] at which frequency-dependent elements are
        evaluated; 0 (default) gives the static stiffness (``k_cs``).
    element_stiffness : array_like, shape (n_elements,), optional
        Element stiffnesses to use instead.
    n_modes : int, optional
        Only the lowest ``n_modes`` flexible modes. On a large train
        (``n_dof >= torsionlab.sparse.SPARSE_MIN_DOF``) they are found by sparse
        shift-invert Lanczos (:func:`torsionlab.sparse.lowest_modes`) instead of
        a dense ``eigh`` of every mode.

    Returns
    -------
    ModalResult
    """
    if n_modes is not None:
        from .sparse import SPARSE_MIN_DOF, lowest_modes
        if int(n_modes) < 1:
            raise TorsionlabError("n_modes must be at least 1", field="n_modes", value=n_modes)
        if system.n_dof >= SPARSE_MIN_DOF and int(n_modes) < system.n_dof // 2:
            return lowest_modes(system, int(n_modes), omega, element_stiffness)
        full = modes(system, omega, element_stiffness)
        m = min(int(n_modes), full.omega.size)
        return ModalResult(system, full.omega[:m], full.shapes_dof[:, :m], full.rigid_body_modes,
                           full.rigid_shapes_dof, full.element_stiffness[:m], "static")
    k = system.stiffness_values(omega) if element_stiffness is None else np.asarray(element_stiffness, float)
    K = (system.B.T * k) @ system.B  # Σ k_e b_e b_eᵀ without an n_el × n² tensor (large trains)
    lam, phi = scipy.linalg.eigh(K, system.J)
    nr = rigid_body_count(system, k)
    phi = _normalise_signs(phi, system.T)
    flex = np.sqrt(np.maximum(lam[nr:], 0.0))
    return ModalResult(system, flex, phi[:, nr:], nr, phi[:, :nr],
                       np.tile(k, (len(flex), 1)), "static")


_SQRT_EPS = float(np.sqrt(np.finfo(float).eps))


def self_consistent_modes(system: System, tol: float = 1e-10, max_iter: int = 500,
                          n_modes: int | None = None) -> ModalResult:
    """Modes with every frequency-dependent element taken at the mode's own frequency.

    For the i-th flexible mode the fixed point ``ω = g_i(ω)`` is sought, where
    ``g_i(ω)`` is the i-th natural frequency of the train whose elements are
    evaluated at ω. All modes iterate together (one batched eigen-solve per
    step). Because ``k_c(ω)`` rises with ω, every ``g_i`` is non-decreasing and
    ``g_i <= g_{i+1}`` pointwise, so the fixed points come out in ascending
    order and distinct modes cannot collapse onto one branch; the slope of
    ``g_i`` is below 1/2 for Eq. 1 (``ω dk/dω <= k``, and ``∂ω_i/∂k <= ω_i/(2k)``),
    so the iteration is a contraction.

    Parameters
    ----------
    system : System
    tol : float
        Relative convergence tolerance on ω. A mode whose relative step is at most
        √ε and has stopped shrinking (it is at the eigen-solver's rounding level, which
        for a very soft mode can exceed ``tol``) counts as converged.
    max_iter : int
    n_modes : int, optional
        Only the lowest ``n_modes`` flexible modes.

    Returns
    -------
    ModalResult
        ``method == "self-consistent"``; ``element_stiffness[i]`` holds the
        stiffnesses at mode i's converged frequency and ``shapes_dof[:, i]``
        the i-th mode of that train.

    Raises
    ------
    TorsionlabError
        If the iteration does not converge within ``max_iter`` steps.
    """
    static = modes(system)
    nr = static.rigid_body_modes
    m = len(static.omega) if n_modes is None else min(n_modes, len(static.omega))
    if not system.frequency_dependent.any():
        return ModalResult(system, static.omega[:m], static.shapes_dof[:, :m], nr,
                           static.rigid_shapes_dof, static.element_stiffness[:m], "self-consistent")
    w = static.omega[:m].copy()
    idx = np.arange(m)
    step_prev = np.full(m, np.inf)
    stalls = np.zeros(m, dtype=int)
    for _ in range(max_iter):
        k = system.stiffness_values(w)  # (m, n_el): mode i's train at its own frequency
        lam, phi = batched_eigen(system, k)
        w_new = np.sqrt(np.maximum(lam[idx, nr + idx], 0.0))
        step = np.abs(w_new - w) / np.where(w_new > 0, w_new, 1.0)
        # a mode whose relative step is already at the eigen-solver's rounding level and no
        # longer shrinks has converged as far as the arithmetic allows: a very soft mode
        # (ω ≪ the largest ω) carries an absolute rounding error ≈ ε·λ_max/(2ω) that can
        # exceed ``tol`` relative; the contraction (slope < 1/2) halves any real step, so
        # two steps in a row that do not halve are rounding
        stalls = np.where((step <= _SQRT_EPS) & (step >= 0.5 * step_prev), stalls + 1, 0)
        done = np.all((step <= tol) | (stalls >= 2))
        step_prev = step
        w = w_new
        if done:
            break
    else:
        bad = int(np.argmax(np.abs(w_new - w) / w_new)) + 1
        raise TorsionlabError(f"self-consistent iteration did not converge in {max_iter} steps",
                              field="mode", value=bad)
    k = system.stiffness_values(w)
    lam, phi = batched_eigen(system, k)
    shapes = _normalise_signs(phi[idx, :, nr + idx].T, system.T)
    return ModalResult(system, np.sqrt(np.maximum(lam[idx, nr + idx], 0.0)), shapes, nr,
                       static.rigid_shapes_dof, k, "self-consistent")


def natural_frequency_sweep(powertrain, gears, element: str | None = None, values=None,
                            n_modes: int = 4) -> pd.DataFrame:
    """Natural frequencies vs. one element's stiffness, for several gears (Fig. 9).

    Parameters
    ----------
    powertrain : Powertrain
    gears : iterable of str or None
        Gear ids (``[None]`` for a model without a gear table).
    element : str, optional
        Element whose static stiffness is swept (default: the coupling, K7).
    values : array_like
        Stiffness values [N·m/rad] (``k_cs`` for the coupling).
    n_modes : int
        Number of lowest flexible modes reported.

    Returns
    -------
    pandas.DataFrame
        Tidy table with columns ``gear``, ``element``, ``stiffness_Nm_per_rad``,
        ``mode``, ``frequency_hz`` (all elements at zero-frequency stiffness,
        like ``torsionlab modes``).

    Notes
    -----
    Vectorised: the Cholesky-reduced stiffness is ``A₀ + v g gᵀ`` (rank 1 in the swept
    value v), built for all values by broadcasting; one batched ``eigvalsh`` per gear.
    """
    import pandas as pd
    element = element or powertrain.roles.get("coupling")
    if element is None:
        raise TorsionlabError("no element to sweep: give one (the model has no coupling)",
                              source=powertrain.source, field="element")
    values = np.asarray(values, dtype=float)
    if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)) or np.any(values <= 0):
        raise TorsionlabError("stiffness values must be positive finite numbers",
                              source=powertrain.source, field="values", value=values.tolist()[:5])
    frames = []
    for g in gears:
        system = powertrain.for_gear(g)
        j = system.element_index(element)
        # one element varies: L⁻¹KL⁻ᵀ = A₀ + v g_j g_jᵀ (rank-1 in v), built by broadcasting
        L = np.linalg.cholesky(system.J)
        G = system.B @ np.linalg.inv(L).T                    # rows b_eᵀ L⁻ᵀ
        k0 = system.static_stiffness.copy()
        k0[j] = 0.0
        A = (G.T * k0) @ G + values[:, None, None] * np.outer(G[j], G[j])
        lam = np.linalg.eigvalsh(A)
        nr = rigid_body_count(system)
        m = min(n_modes, system.n_dof - nr)
        f = np.sqrt(np.maximum(lam[:, nr:nr + m], 0.0)) / TWO_PI
        frames.append(pd.DataFrame({
            "gear": str(g) if g is not None else "",
            "element": element,
            "stiffness_Nm_per_rad": np.repeat(values, m),
            "mode": np.tile(np.arange(1, m + 1), values.size),
            "frequency_hz": f.ravel(),
        }))
    return pd.concat(frames, ignore_index=True)


def damped_modes(system: System, frozen_at_hz: float | None = None) -> pd.DataFrame:
    """Complex (damped) modes of the non-proportionally damped train.

    The first-order form ``ẋ = A x`` with ``x = (q, q̇)`` and
    ``A = [[0, I], [−J⁻¹K, −J⁻¹C]]`` is solved with ``scipy.linalg.eigvals``;
    every under-damped pair ``λ = −ζω_n ± iω_n√(1−ζ²)`` gives one row.
    Rigid-body (λ = 0) and over-damped (real λ) roots are left out.

    Parameters
    ----------
    system : System
    frozen_at_hz : float, optional
        Frequency [Hz] at which frequency-dependent elements (the coupling's
        ``k_c(ω)`` and hysteretic ``c_c = κ k_c/ω``) are frozen; required when
        the train has such elements.

    Returns
    -------
    pandas.DataFrame
        Columns ``natural_frequency_hz`` (|λ|/2π), ``damped_frequency_hz``
        (Im λ/2π) and ``damping_ratio`` (−Re λ/|λ|), ascending in frequency.
    """
    import pandas as pd
    if system.frequency_dependent.any() and not (frozen_at_hz and frozen_at_hz > 0):
        raise TorsionlabError("the train has frequency-dependent elements: give the frequency at "
                              "which to freeze them", field="frozen_at_hz", value=frozen_at_hz)
    w = TWO_PI * (frozen_at_hz if frozen_at_hz else 1.0)
    zc = system.element_complex_stiffness(np.asarray(w, float))
    K = (system.B.T * zc.real) @ system.B
    C = (system.B.T * (zc.imag / w)) @ system.B
    n = system.n_dof
    Jinv = np.linalg.inv(system.J)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Jinv @ K, -Jinv @ C]])
    lam = scipy.linalg.eigvals(A)
    scale = np.abs(lam).max()
    lam = lam[(lam.imag > 1e-9 * scale) & (np.abs(lam) > 1e-6 * scale)]  # drop rigid-body roots
    wn = np.abs(lam)
    order = np.argsort(wn)
    lam, wn = lam[order], wn[order]
    return pd.DataFrame({"natural_frequency_hz": wn / TWO_PI,
                         "damped_frequency_hz": lam.imag / TWO_PI,
                         "damping_ratio": -lam.real / wn})


def nearest_damped_mode(system: System, frequency_hz: float) -> dict:
    """The complex mode that resonates nearest an excitation frequency.

    Frequency-dependent elements are frozen at ``frequency_hz`` (Eq. 1–2), the
    complex modes are computed by :func:`damped_modes`, and the one whose
    damped frequency is nearest ``frequency_hz`` is returned. With
    non-proportional damping (crank damper, converter, meshes) a resonance
    peak can sit between two undamped natural frequencies; the damped
    frequency is where it really is.

    Returns
    -------
    dict
        ``mode`` (1-based, ascending complex-mode number), ``natural_frequency_hz``
        (damped frequency Im λ/2π), ``damping_ratio``.
    """
    d = damped_modes(system, frozen_at_hz=frequency_hz)
    if d.empty:
        return {"mode": 0, "natural_frequency_hz": float("nan"), "damping_ratio": float("nan")}
    m = int(np.argmin(np.abs(d.damped_frequency_hz.to_numpy() - frequency_hz)))
    return {"mode": m + 1, "natural_frequency_hz": float(d.damped_frequency_hz[m]),
            "damping_ratio": float(d.damping_ratio[m])}
