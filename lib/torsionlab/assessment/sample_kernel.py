"""The assessment of many samples of one gear at once: the refinement rule vectorised over samples.

:class:`SampleKernel` gives, for each of many response cases of one gear (a study's samples:
coupling stiffness and damping factor; per-cylinder gas-torque weights), the largest utilisation
of every check over the case's adaptively refined speeds — the same values as
:func:`torsionlab.assessment.core._refine_sets` on :class:`~torsionlab.assessment.kernel.GearKernel`
(the engine of :func:`~torsionlab.assessment.assess`) to rounding, and the same refined speeds —
organised for throughput (issue 16):

* **one store of base products per process**, keyed by speed, laid out point-major
  ``(points, orders, ·)``; the products come from :meth:`GearKernel._products` (the kernel's own
  damped modal superposition, Eq. 7). The initial grid and the refinement midpoints (rounded to
  1e-9 r/min by the rule) coincide between samples, so after a few hundred samples nearly every
  refinement speed is stored (gear 6, 400 speeds: ~3500 speeds, ~110 MB; bounded by
  :data:`STORE_BYTES`, a fuller store is dropped and rebuilt). Speed-dependent tables (cylinder
  spectra, Eq. 2's κ, mean-torque terms, limits) are kept per load;
* **the coupling by the exact rank-1 (Sherman–Morrison) update** per (sample, speed, order):
  ``Δ = k_c(ω)(1 + iκ) − (k_ref + iω c_ref)`` (Eq. 1–2), ``β = Δ A_c/(1 + Δ g_c)``, ``α = F β``,
  element torques ``T = F zA − α zg``. Their amplitudes come from the **Gram form**
  ``|T|² = |F|²|zA|² − 2 Re(|F|²β · conj(zA) zg) + |F|²|β|² |zg|²``: four stored real rows per
  (speed, order, output) and four coefficients per (sample, speed, order), one small matrix product
  per stored speed for all the samples at that speed (the amplitudes of 26 elements, the node
  angle and the power elements' deflections at once); the coupling's own torque is
  ``|F A_c k_c(1 + iκ)/(1 + Δ g_c)|``. Cases that change cylinders (misfire, gain/phase scatter;
  per-throw terms ``γ_t zy0_t``) or the phase-correct synthesis take the complex form of
  :meth:`GearKernel._items`;
* **the refinement rule on one pool of points per chunk of cases**, each point with its left and
  right neighbour: every local peak of every check's utilisation within the candidate fraction
  of its maximum gets its two midpoints, a case stops when no maximum changed by the tolerance or
  more. A step tests only the points whose neighbours changed (the maxima, hence the thresholds,
  only grow, so an untouched point cannot become a candidate; where a check's maximum becomes
  positive its case is tested whole).

Only the fast path is covered (one frequency-dependent element, the coupling; an engine with
cylinder spectra): :meth:`SampleKernel.supports`.

Two kernels (``accel``): ``"numpy"``, the reference — items sorted by stored speed, one small
matrix product per (stored speed, order) for all the items at that speed, one contiguous square
root, order sums — and ``"numba"`` (optional, ``pip install -e '.[fast]'``): the same
expressions compiled into one loop per item (the Gram coefficients, the 28 columns' ``|T|²``,
square roots and order sums; the 79 linear checks; the rule's candidate test, which stops at a
point's first candidate check). The numba kernel gives the same refined speeds for every case
and maxima equal to the numpy kernel's within 1.3e-15 relative (2000 cases; tested at 1e-14),
both within 2e-15 of ``_refine_sets`` (the complex form). The numpy kernel's results are
bit-identical to the session-4 code (2000 cases).

Measured (``benchmarks/bench_study.py --samples 10000``, gear 6, full load, 400 speeds, the
shared 2-core AMD EPYC of session 5 at load 3.4–6.5, process CPU time): numba kernel 2.8 ms of
CPU per coupling sample in one process (360 samples/s per core), 2.3 ms on a pool worker (440/s);
numpy kernel 4.9–6.0 ms (167–204/s), the session-4 code 4.9–5.5 ms (182–205/s) in the same half
hour; interleaved in one process the numba kernel takes 0.42–0.43× and the numpy kernel
0.93–0.98× the session-4 code's CPU (session 4, another CPU: 5.8–6.0 ms); the reference
``_refine_sets`` 18.6 ms. Of the numpy kernel's time ~2.5 ms is the Gram stage (the products ~0.9 ms and square
roots ~1 ms near the core's throughput: 26 columns × 24 orders per point, ~1100 points per
sample), ~0.8 ms the 84 checks, ~0.6 ms the rule's bookkeeping; the numba kernel's Gram stage is
~0.6 ms, its checks ~0.3 ms.

Pruning was studied and dropped. A threshold-only pruning of points by a triangle-inequality
bound (session 4): the bound is tight (median 1.04×) but the crank shafts' stress checks are
flat over speed (60–80 % of the grid points above 0.8 × their maximum), so ~97 % of the points
still needed exact values. Lower and upper bounds with the rule's local-peak condition do not
help either: in the flat regions a point's candidacy is decided by comparing nearly equal
neighbours (``u ≥ left``, ``u ≥ right``), which bounds ~4 % wide cannot decide, and the lower
bound ``Σ_o |F_o| | |a| − |β||b| |`` costs an elementwise pass per (order, column), as much in
numpy as the exact square root it would save.
"""
from __future__ import annotations

import numpy as np

from ..components.coupling import coupling_stiffness as _kc
from . import methods

__all__ = ["SampleKernel", "STORE_BYTES", "BLOCK_ITEMS", "CHUNK_CASES", "KERNELS", "numba_available"]

#: Largest store of base products per kernel [bytes]; a fuller store is dropped and rebuilt.
STORE_BYTES = 256 * 2 ** 20
#: (case, speed) items per evaluation block (the block's arrays stay in the core's cache).
BLOCK_ITEMS = 40
#: Items per call of the per-item stage (bounds its (items, orders) temporaries).
SUPER_ITEMS = 4096
#: Items per matrix product of the Gram form (bounds its (items, orders, outputs) output).
GEMM_ITEMS = 128
#: Cases refined together (bounds the working arrays: checks × speeds × cases).
CHUNK_CASES = 32


def _util(v, l):
    """Utilisation ``|v|/l`` (``l > 0``), else inf where ``v ≠ 0`` (= ``core._util``)."""
    if np.all(l > 0):                   # the common case: the same values, fewer temporaries
        return np.abs(v) / l
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(l > 0, np.abs(v) / np.where(l > 0, l, 1.0), np.where(np.abs(v) > 0, np.inf, 0.0))


#: Kernels of the Gram stage: "numpy" (the reference) and "numba" (optional, ``pip install -e '.[fast]'``).
KERNELS = ("numpy", "numba")
_NUMBA = {}


def numba_available() -> bool:
    """Whether the optional numba kernel can be used (numba importable)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def _gram_numba():
    """The compiled Gram stage (built on first use; numba's on-disk cache across processes):
    per item ``i`` (store point ``p[i]``) and order ``o`` the coefficients ``|F|², −2|F|² Re β,
    2|F|² Im β, |F|²|β|²`` on the stored rows give ``|T|²`` of every Gram column (the same
    expressions as the numpy stage's ``coef`` and product); the first ``nsq`` columns are summed
    over the orders as amplitudes ``√max(|T|², 0)`` (NaN kept), the others (the power elements'
    squared deflections) are returned per order as ``max(|T|², 0)``, and the columns ``cvc`` also
    per order as amplitudes. Sums run over the orders in order (as numpy's sum over that axis)."""
    fn = _NUMBA.get("gram")
    if fn is not None:
        return fn
    import numba

    @numba.njit(cache=True, nogil=True, error_model="numpy")
    def gram_stage(gram, p, F2, beta, nsq, cvc, sm, xp, av):
        n, O = F2.shape
        ncol = gram.shape[3]
        npw = ncol - nsq
        ncv = cvc.shape[0]
        acc = np.zeros(nsq)
        for i in range(n):
            g = gram[p[i]]
            acc[:] = 0.0
            for o in range(O):
                f2 = F2[i, o]
                br = beta[i, o].real
                bi = beta[i, o].imag
                c0 = f2
                c1 = f2 * (-2.0 * br)
                c2 = f2 * (2.0 * bi)
                c3 = f2 * (br * br + bi * bi)
                g0 = g[o, 0]
                g1 = g[o, 1]
                g2 = g[o, 2]
                g3 = g[o, 3]
                for c in range(nsq):
                    v = c0 * g0[c] + c1 * g1[c] + c2 * g2[c] + c3 * g3[c]
                    acc[c] += np.sqrt(0.0 if v < 0.0 else v)
                for q in range(npw):
                    c = nsq + q
                    v = c0 * g0[c] + c1 * g1[c] + c2 * g2[c] + c3 * g3[c]
                    xp[q, i, o] = 0.0 if v < 0.0 else v
                for q in range(ncv):
                    c = cvc[q]
                    v = c0 * g0[c] + c1 * g1[c] + c2 * g2[c] + c3 * g3[c]
                    av[q, i, o] = np.sqrt(0.0 if v < 0.0 else v)
            for c in range(nsq):
                sm[i, c] = acc[c]

    _NUMBA["gram"] = gram_stage
    return gram_stage


def _lin_numba():
    """The compiled linear checks (the same expressions as :meth:`SampleKernel._checks`' numpy
    form, hence the same values): vibratory-only columns ``T[e] w``, the others
    ``|T[e] fac + pre| / den``, the per-load tables read at (load row, stored point)."""
    fn = _NUMBA.get("lin")
    if fn is not None:
        return fn
    import numba

    @numba.njit(cache=True, nogil=True, error_model="numpy")
    def lin_checks(T, li, p, ez, linw, eg, fac, pre, den, u, a):
        n = T.shape[0]
        nz, ng = ez.shape[0], eg.shape[0]
        for i in range(n):
            lr, pr = li[i], p[i]
            for j in range(nz):
                u[i, a + j] = T[i, ez[j]] * linw[lr, pr, j]
            for j in range(ng):
                u[i, a + nz + j] = abs(T[i, eg[j]] * fac[j] + pre[lr, pr, j]) / den[lr, pr, j]

    _NUMBA["lin"] = lin_checks
    return lin_checks


def _peaks_numba():
    """The compiled candidate test of the refinement rule (the same comparisons as the numpy
    form: a point is a candidate when in some check ``u >= left``, ``u >= right`` and
    ``u >= threshold``, each false with a NaN; stops at the first such check)."""
    fn = _NUMBA.get("peaks")
    if fn is not None:
        return fn
    import numba

    @numba.njit(cache=True, nogil=True)
    def peaks(U, t, left, right, cid, thr):
        nt = t.shape[0]
        nchk = U.shape[1]
        m = np.zeros(nt, np.bool_)
        for r in range(nt):
            i = t[r]
            a, b, c = left[i], right[i], cid[i]
            for j in range(nchk):
                u = U[i, j]
                if u >= thr[c, j] and u >= U[a, j] and u >= U[b, j]:
                    m[r] = True
                    break
        return m

    _NUMBA["peaks"] = peaks
    return peaks


def _seg_max(u, starts):
    """Per segment (rows from ``starts``) the largest finite utilisation (non-finite as −1, the
    rule's maximum) and the largest with non-finite as inf (the result's)."""
    fin = np.isfinite(u)
    if fin.all():
        m = np.maximum.reduceat(u, starts, axis=0)
        return m, m.copy()
    return (np.maximum.reduceat(np.where(fin, u, -1.0), starts, axis=0),
            np.maximum.reduceat(np.where(fin, u, np.inf), starts, axis=0))


class SampleKernel:
    """Refined check maxima of many cases of one gear (see the module docstring).

    Parameters
    ----------
    kernel : GearKernel
        The gear's kernel (fast path: :meth:`supports`).
    grid : array_like
        Initial speed grid [r/min] (the assessment's ``speed_grid``).
    refinement : dict
        ``tolerance``, ``candidate_fraction``, ``max_iterations`` (the limits file's).
    store_bytes : int
        Bound of the store of base products [bytes].
    accel : str
        Kernel of the Gram stage: ``"numpy"`` (default, the reference) or ``"numba"`` (the same
        expressions compiled into one loop per item; equal to the numpy stage to rounding and
        with the same refinement decisions, tested; needs the ``fast`` extra).
    """

    def __init__(self, kernel, grid, refinement, store_bytes: int = STORE_BYTES, accel: str = "numpy"):
        if not self.supports(kernel):
            raise ValueError("SampleKernel needs the kernel's fast path (coupling basis, cylinder spectra)")
        if accel not in KERNELS:
            raise ValueError(f"accel must be one of {KERNELS}, not {accel!r}")
        if accel == "numba" and not numba_available():
            raise ImportError("accel='numba' needs numba: pip install -e '.[fast]'")
        self.accel = accel
        self.ker = k = kernel
        self.grid = np.asarray(grid, float)
        self.tol = float(refinement["tolerance"])
        self.frac = float(refinement["candidate_fraction"])
        self.max_iter = int(refinement["max_iterations"])
        self.store_bytes = int(store_bytes)
        self.nchk = len(k.checks)
        self.O = k.orders.size
        self.ne, self.nq = k.ne, k.q_cols.size
        self.cpos = k.cpos
        self.omega_c0 = k.cpl.omega_c0 if k.cpl is not None else None
        b = k.ev.basis
        self.k_ref, self.c_ref = b.k_ref, b.c_ref
        self.lin_spd = [(j, Ls[1], Ls[2]) for j, Ls in enumerate(k.lin_lim) if Ls[0] == "speed"]
        self.lin_base = np.where(np.isnan(k.lin_const), 0.0, k.lin_const)
        self.cvib = [(chk,) + tuple(k.checks[chk].spec[1:]) for chk in k.k_cvib]
        # angle checks (a node's angle, or its twist to a reference node): GearKernel._angles on
        # the nodes' small columns
        self._node_q = [k.q_pos[k.ne + i] for i in range(k.nn)]
        self.n_angle = len(k.angle_k)
        self.gram_ok = k.synthesis == "sum"
        # Gram columns: the elements but the coupling (its torque from its twist), the node
        # angles (both summed as amplitudes), then the power elements' deflections (squared)
        # (only the elements a check reads: the linear checks' and the vibratory-torque checks')
        used = {int(e) for e in np.atleast_1d(k.lin_e)} | {int(k.pos[e]) for (_, e, _, _, _) in self.cvib}
        self._gel = [e for e in range(k.ne) if e != k.cpos and e in used]
        pw_q = [k.q_pos[pe] for pe in k.power_e]
        self._gq = pw_q
        self._nsq = len(self._gel) + self.n_angle
        # utilisation columns kept in the order lin, mean, cvib, power, angle (contiguous blocks;
        # the refinement rule treats every check alike, the results are put back in check order)
        perm, self._span = [], {}
        self._lin_zero = np.flatnonzero(k.lin_mfac == 0) if k.k_lin else np.zeros(0, int)
        self._lin_gen = np.flatnonzero(k.lin_mfac != 0) if k.k_lin else np.zeros(0, int)
        lin_order = np.r_[self._lin_zero, self._lin_gen].astype(int)          # lin index per column
        self._lin_col = np.empty(len(k.k_lin), int)
        self._lin_col[lin_order] = np.arange(len(k.k_lin))
        self._lin_bad = False
        if k.k_lin:                                  # the numba form's index and factor arrays
            self._lin_ez = np.ascontiguousarray(np.atleast_1d(k.lin_e)[self._lin_zero], dtype=np.int64)
            self._lin_eg = np.ascontiguousarray(np.atleast_1d(k.lin_e)[self._lin_gen], dtype=np.int64)
            self._lin_fg = np.ascontiguousarray(np.atleast_1d(k.lin_fac)[self._lin_gen], dtype=float)
        lin_checks = [k.k_lin[j] for j in lin_order]
        for kind, idx in (("lin", lin_checks), ("mean", k.k_mean), ("cvib", k.k_cvib), ("power", k.k_power),
                          ("angle", k.k_angle)):
            self._span[kind] = (len(perm), len(perm) + len(idx))
            perm += list(idx)
        self._perm = np.array(perm, dtype=int)                                # internal column -> check
        self._col = {chk: i for i, chk in enumerate(perm)}
        self.resets = -1
        self.reset(full=not self.gram_ok)

    @staticmethod
    def supports(kernel) -> bool:
        """Whether ``kernel`` evaluates on the fast path (what this class reproduces)."""
        return bool(kernel.ev.fast and kernel.has_spectra)

    # ------------------------------------------------------------------ store
    def reset(self, full=None):
        """Drop the store of base products and the per-load tables (``full``: keep the complex
        products too, needed by cases that change cylinders or by the phase-correct synthesis)."""
        if full is not None:
            self.full = bool(full)
        self.n = 0
        self.cap = 0
        self.arr = {}
        self.sorted = np.zeros(0)
        self.perm = np.zeros(0, dtype=int)
        self.throws = ()
        self.loads = []                # load fractions of the per-load tables (their first axis)
        self.lt = {}                   # per-load tables (n_loads, cap, ...)
        self.resets += 1

    @property
    def nbytes(self) -> int:
        """Bytes held by the store and its per-load tables."""
        return int(sum(v.nbytes for v in self.arr.values()) + sum(v.nbytes for v in self.lt.values()))

    def _point_bytes(self, throws) -> int:
        O, ne, nq = self.O, self.ne, self.nq
        per = O * 32 * (ne + nq - 1) + O * (32 + 8 * (3 + len(self.cvib) + len(self.ker.k_power)))
        if self.full:
            per += O * (2 * ne + 2 * nq) * 16
        per += len(throws) * O * (ne + nq) * 16
        per += max(1, len(self.loads)) * (O * 32 + 16 + 8 * (len(self.ker.k_lin) * 2 + len(self.ker.k_mean)))
        return per

    def _grow(self, need):
        """Capacity for ``need`` points (amortised doubling)."""
        if need <= self.cap:
            return
        cap = max(2 * self.cap, need, 512)
        for d in (self.arr, self.lt):
            for key, v in list(d.items()):
                ax = 1 if d is self.lt else 0
                shape = list(v.shape)
                shape[ax] = cap
                new = np.empty(shape, v.dtype)
                if ax == 0:
                    new[:self.n] = v[:self.n]
                else:
                    new[:, :self.n] = v[:, :self.n]
                d[key] = new
        self.cap = cap

    def _static_rows(self, pr, s):
        """Speed-only tables of new points (from the kernel's products ``pr``, (O, S, ·))."""
        k = self.ker
        w = pr["w"].T                                                         # (S, O)
        Aq, gq = pr["Aq"].transpose(1, 0, 2), pr["gq"].transpose(1, 0, 2)      # (S, O, nq)
        zA, zg = pr["zA"].transpose(1, 0, 2), pr["zg"].transpose(1, 0, 2)      # (S, O, ne)
        out = {"w": w, "Ac": Aq[..., -1], "gc": gq[..., -1], "zref": self.k_ref + 1j * w * self.c_ref,
               "kc1": _kc(w, 1.0, self.omega_c0) if self.omega_c0 is not None else np.ones_like(w)}
        if self.full:
            out.update(zA=zA, zg=zg, Aq=Aq, gq=gq)
        # Gram rows of a = [zA, Aq'] and b = [zg, gq'] (q' = the small columns but b_c):
        # |F a − α b|² = |F|²|a|² − 2 Re(F̄α ā b) + |α|²|b|²  (the rank-1 update, Eq. 7)
        a = np.concatenate([zA[..., self._gel], self._angle_cols(Aq), Aq[..., self._gq]], axis=-1)
        b = np.concatenate([zg[..., self._gel], self._angle_cols(gq), gq[..., self._gq]], axis=-1)
        q = np.conj(a) * b
        out["gram"] = np.stack([a.real ** 2 + a.imag ** 2, q.real, q.imag, b.real ** 2 + b.imag ** 2], axis=2)
        for q, (chk, e, TKW, fref, ex) in enumerate(self.cvib):
            out[("cvlim", q)] = methods.coupling_permissible_vibratory_torque(TKW, w / (2 * np.pi), fref, ex)
        # the power checks' 0.5 ω Im z (the coupling's: 0.5 ω, its Im z is per sample)
        out["hw"] = 0.5 * w
        for q, pe in enumerate(k.power_e):
            if pe == k.cpos:
                continue
            if k._zlin:
                zi = k._z0[pe].imag + w * k._zc[pe]
            else:
                zi = k._z(pr["w"])[..., pe].imag.T
            out[("hwz", q)] = out["hw"] * zi
        return out

    def _angle_cols(self, X):
        """The angle checks' columns (…, nA) from the small columns ``X`` (…, nq) (linear, so it
        passes the rank-1 update): :meth:`GearKernel._angles` on the node columns."""
        return self.ker._angles(X[..., self._node_q])

    def _throw_rows(self, s, throws):
        pr = self.ker._products(s, tuple(throws), ag=False)
        out = {}
        for t in throws:
            out[("zy0", t)] = pr[("zy0", t)].transpose(1, 0, 2)
            out[("y0q", t)] = pr[("y0q", t)].transpose(1, 0, 2)
        return out

    def _load_rows(self, s, load, Ac=None, kc1=None):
        """Per-load tables of speeds ``s``: spectra F, F − D (S, O), κ, mean-torque terms, limits
        (``Ac``, ``kc1``: the stored rows of these speeds; default the store's)."""
        k = self.ker
        self._Ac_rows = self.arr["Ac"][:self.n] if Ac is None else Ac
        self._kc1_rows = self.arr["kc1"][:self.n] if kc1 is None else kc1
        f, d = k.spectra(s, load)                                             # (O, S) each
        Tm = np.abs(np.atleast_1d(k.ev.engine.mean_torque(s, load)))
        mean = Tm[:, None] * k.flowarm                                        # (S, ne)
        lim = self.lin_base + k.lin_rmean * mean[:, k.lin_e]                  # (S, n_lin)
        for j, fn, row in self.lin_spd:
            lim[:, j] = fn(s)[row]
        k._mean_stress_limits(lim, mean, k.lin_e)                           # limits of the mean stress
        F = f.T
        Ac = self._Ac_rows
        if k.k_lin:
            self._lin_bad = self._lin_bad or not bool(np.all(lim > 0))
        meanV = mean[:, k.mean_e]
        return {"F": F, "FD": (f - d).T, "K": k.ev.kappa_for(s, load), "F2": F.real ** 2 + F.imag ** 2,
                "FAkc": np.abs(F) * np.abs(Ac) * self._kc1_rows,
                "linpre": mean[:, k.lin_e] * k.lin_mfac, "linL": lim,
                # u = |T·fac + pre| / (|div| L) where L > 0 (the kernel's |v|/l with v = (…)/div)
                "linden": np.where(lim > 0, np.abs(k.lin_div) * lim, np.nan),
                "linpre_g": (mean[:, k.lin_e] * k.lin_mfac)[:, self._lin_gen],
                "linden_g": np.where(lim > 0, np.abs(k.lin_div) * lim, np.nan)[:, self._lin_gen],
                "linw": (np.abs(k.lin_fac) / np.where(lim > 0, np.abs(k.lin_div) * lim, np.nan))[:, self._lin_zero],
                "umean": _util(meanV, np.broadcast_to(k.mean_L, meanV.shape)), "meanV": meanV}

    def _put(self, d, rows, a, b, li=None):
        for key, v in rows.items():
            v = np.asarray(v)
            if key not in d:
                if li is None:
                    d[key] = np.empty((self.cap,) + v.shape[1:], v.dtype)
                else:
                    d[key] = np.empty((len(self.loads), self.cap) + v.shape[1:], v.dtype)
            if li is None:
                d[key][a:b] = v
            else:
                d[key][li, a:b] = v

    def _add_load(self, load):
        """A per-load table for ``load`` on every stored point."""
        self.loads.append(float(load))
        L = len(self.loads)
        for key, v in list(self.lt.items()):                                  # one more load row
            new = np.empty((L,) + v.shape[1:], v.dtype)
            new[:L - 1] = v
            self.lt[key] = new
        if self.n:
            self._put(self.lt, self._load_rows(self._speeds(), load), 0, self.n, li=L - 1)

    def _speeds(self):
        return self.arr["s"][:self.n]

    def _add_throws(self, throws):
        """Per-throw responses for ``throws`` on every stored point."""
        new = tuple(t for t in sorted(set(throws)) if t not in self.throws)
        if not new:
            return
        if self.n:
            self._put(self.arr, self._throw_rows(self._speeds(), new), 0, self.n)
        self.throws = tuple(sorted(self.throws + new))

    def index(self, x, loads=(), throws=(), full=False):
        """Store indices of speeds ``x`` (added where missing; per-load tables for ``loads``,
        per-throw responses for ``throws``; ``full``: with the complex products)."""
        x = np.asarray(x, float)
        if (full or throws) and not self.full:
            self.reset(full=True)
        throws = tuple(sorted(set(int(t) for t in throws) | set(self.throws)))
        if self.n:
            pos = np.minimum(np.searchsorted(self.sorted, x), self.n - 1)
            miss = x[self.sorted[pos] != x]
            n_miss = np.unique(miss).size if miss.size else 0
            if (self.n + n_miss) * self._point_bytes(throws) > self.store_bytes:
                self.reset()                                                   # bounded memory
        for ld in loads:
            if float(ld) not in self.loads:
                self._add_load(ld)
        self._add_throws(throws)
        if self.n:
            pos = np.minimum(np.searchsorted(self.sorted, x), self.n - 1)
            hit = self.sorted[pos] == x
        else:
            hit = np.zeros(x.shape, bool)
        if not hit.all():
            miss = np.unique(x[~hit])
            a, b = self.n, self.n + miss.size
            self._grow(b)
            pr = self.ker._products(miss)
            rows = self._static_rows(pr, miss)
            rows["s"] = miss
            self._put(self.arr, rows, a, b)
            if self.throws:
                self._put(self.arr, self._throw_rows(miss, self.throws), a, b)
            for li, ld in enumerate(self.loads):
                self._put(self.lt, self._load_rows(miss, ld, rows["Ac"], rows["kc1"]), a, b, li=li)
            self.n = b
            s_all = self.arr["s"][:b]
            self.perm = np.argsort(s_all, kind="stable")
            self.sorted = s_all[self.perm]
            pos = np.searchsorted(self.sorted, x)
        return self.perm[pos]

    # ------------------------------------------------------------------ cases
    def _case_table(self, cases):
        k = self.ker
        loads = sorted({float(c.load) for c in cases})
        thr = sorted({t for c in cases for t in k.throws_needed(c)})
        ct = np.zeros((len(cases), self.O, k._nt), complex)
        for i, c in enumerate(cases):
            if c.per_cylinder:
                ct[i] = k._throw_coefficients(c)
        gram = np.array([self.gram_ok and not c.per_cylinder for c in cases], bool)
        return {"loads": loads, "throws": thr, "ct": ct, "nz": np.abs(ct).max(axis=1) > 0, "gram": gram,
                "k_cs": np.array([k._kcs(c) for c in cases], float),
                "kap": np.array([np.nan if c.kappa is None else float(c.kappa) for c in cases], float),
                "load": np.array([float(c.load) for c in cases])}

    def utilisations(self, x, cidx, tab, out=None):
        """Utilisation of every check (N, n_checks) of items: speed ``x[i]`` of case ``cidx[i]``
        (columns in the internal order: check ``_perm[j]`` in column ``j``; into ``out`` if given)."""
        x = np.asarray(x, float)
        cidx = np.asarray(cidx, int)
        N = x.size
        if out is None:
            out = np.empty((N, self.nchk))
        if N == 0:
            return out
        gram = tab["gram"][cidx]
        pidx = self.index(x, tab["loads"], tab["throws"], full=not gram.all())
        lpos = np.array([self.loads.index(ld) for ld in tab["load"]], int)     # case -> load row
        for sel, fn in ((np.flatnonzero(gram), self._items_gram), (np.flatnonzero(~gram), self._items)):
            if sel.size > SUPER_ITEMS:          # blocks of whole stored speeds (more items per product)
                sel = sel[np.argsort(pidx[sel], kind="stable")]
            for a in range(0, sel.size, SUPER_ITEMS):
                part = sel[a:a + SUPER_ITEMS]
                out[part] = fn(pidx[part], cidx[part], lpos, tab)
        return out

    def _lg(self, name, li, p):
        """Per-load table ``name`` at items (load row ``li``, stored point ``p``)."""
        v = self.lt[name]
        if v.shape[0] == 1:
            return np.take(v[0], p, axis=0)
        return np.take(v.reshape((-1,) + v.shape[2:]), li * v.shape[1] + p, axis=0)

    def _checks(self, n, p, li, Tsyn, av_cvib, xpow2, kcs, kc1, kap, ang):
        """Utilisations ``(n, n_checks)`` of every check from the items' synthesised element
        torques ``Tsyn`` (n, ne), per-order coupling amplitudes ``av_cvib``, squared power-element
        deflections ``xpow2`` and synthesised angles ``ang`` (the checks of GearKernel._items)."""
        k = self.ker
        A = self.arr
        u = np.empty((n, self.nchk))                                          # internal order (_perm)
        a, b = self._span["lin"]
        if k.k_lin:
            # vibratory-only checks (no mean-torque term): u = T_syn · fac/(|div| L), one product
            z, g = self._lin_zero, self._lin_gen
            ul = u[:, a:b]
            if self.accel == "numba":
                lt = self.lt
                _lin_numba()(Tsyn, li.astype(np.int64, copy=False), p.astype(np.int64, copy=False),
                             self._lin_ez, lt["linw"], self._lin_eg, self._lin_fg, lt["linpre_g"],
                             lt["linden_g"], u, a)
                z = g = np.zeros(0, int)                                      # done
            if z.size:
                np.multiply(Tsyn[:, k.lin_e[z]], self._lg("linw", li, p), out=ul[:, :z.size])
            if g.size:
                v = Tsyn[:, k.lin_e[g]] * k.lin_fac[g]
                v += self._lg("linpre_g", li, p)
                np.abs(v, out=v)
                np.divide(v, self._lg("linden_g", li, p), out=ul[:, z.size:])
            bad = np.isnan(self._lg("linden", li, p)) if self._lin_bad else None
            if bad is not None and bad.any():                                 # limits <= 0
                r, j = np.nonzero(bad)
                vv = (Tsyn[r, k.lin_e[j]] * k.lin_fac[j] + self._lg("linpre", li, p)[r, j]) / k.lin_div[j]
                col = self._lin_col[j]
                ul[r, col] = _util(vv, self._lg("linL", li, p)[r, j])
        if k.k_mean:
            a, b = self._span["mean"]
            u[:, a:b] = self._lg("umean", li, p)
        rows = np.arange(n)
        for q, (chk, e, TKW, fref, ex) in enumerate(self.cvib):
            av = av_cvib[q]                                                   # (n, O)
            lim = A[("cvlim", q)][p]
            j = np.argmax(av / lim, axis=1)
            u[:, self._col[chk]] = _util(av[rows, j], lim[rows, j])
        for q, chk in enumerate(k.k_power):
            pe = k.power_e[q]
            if pe == self.cpos:
                hwz = A["hw"][p] * (kcs[:, None] * kc1 * kap[:, None])
            else:
                hwz = A[("hwz", q)][p]                                        # 0.5 ω Im z, stored
            hwz *= xpow2[q]
            u[:, self._col[chk]] = _util(hwz.sum(axis=1), k.power_L[q])
        if k.k_angle:
            a, b = self._span["angle"]
            u[:, a:b] = _util(ang, k.angle_L)
        return u

    def _items_gram(self, p, c, lpos, tab):
        """:meth:`utilisations` of coupling-only items (no changed cylinder, sum synthesis) by
        the Gram form of the rank-1 update: per (item, order) the four coefficients
        ``|F|², −2 Re μ, 2 Im μ, |α|²`` (``μ = F̄ α``) on the stored rows ``|a|², Re āb, Im āb, |b|²``
        give ``|T|² = |F a − α b|²`` of every element and small column at once, as one small
        matrix product per stored speed for all the items at that speed."""
        k = self.ker
        A = self.arr
        n, O, ne = p.size, self.O, self.ne
        jit = self.accel == "numba"
        if jit:
            # items by stored speed: the items of a speed reuse its stored rows from the cache
            order = np.argsort(p, kind="stable")
            p, c = p[order], c[order]
        else:
            # items sorted by (number of items at their stored speed, speed): the items of a speed
            # are contiguous, the speeds with equal counts too (one product for several speeds)
            o1 = np.argsort(p, kind="stable")
            ps = p[o1]
            starts = np.flatnonzero(np.r_[True, ps[1:] != ps[:-1]])
            cnt = np.diff(np.r_[starts, n])
            po = np.argsort(cnt, kind="stable")                               # speeds by count
            cs = cnt[po]
            first = np.r_[0, np.cumsum(cs)[:-1]]
            order = o1[np.repeat(starts[po] - first, cs) + np.arange(n)]
            p, c = p[order], c[order]
            up = p[first]                                                     # the stored speeds
        li = lpos[c]
        kov = tab["kap"][c]
        kap = np.where(np.isnan(kov), self._lg("K", li, p), kov)                    # (n,)
        kcs = tab["k_cs"][c]
        kc1 = A["kc1"][p]
        sc = kcs * (1.0 + 1j * kap)                                           # k_c(ω)(1 + iκ) = sc k_c1(ω)
        D = sc[:, None] * kc1
        D -= A["zref"][p]                                                     # Δ = k_c(1 + iκ) − (k_ref + iω c_ref)
        den = D * A["gc"][p]
        den += 1.0
        beta = D * A["Ac"][p]
        beta /= den                                                           # α = F β
        F2 = self._lg("F2", li, p)
        Tsyn = np.zeros((n, ne))                                              # unread elements: 0
        gel, nsq, nge = self._gel, self._nsq, len(self._gel)
        pw_cols = [nsq + q for q in range(len(k.power_e))]
        cv_cols = [None if k.pos[e] == self.cpos else gel.index(k.pos[e]) for (_, e, _, _, _) in self.cvib]
        gram = A["gram"]
        if jit:
            cvc = np.array([col for col in cv_cols if col is not None], dtype=np.int64)
            sm = np.empty((n, nsq))
            xp = np.empty((len(pw_cols), n, O))
            av = np.empty((cvc.size, n, O))
            _gram_numba()(gram, p.astype(np.int64, copy=False), F2, beta, nsq, cvc, sm, xp, av)
            Tsyn[:, gel] = sm[:, :nge]
            ang = sm[:, nge:]
            xpow2 = list(xp)
            it = iter(av)
            av_cvib = [None if col is None else next(it) for col in cv_cols]
        else:
            ang, xpow2, av_cvib = self._gram_numpy(p, up, cs, first, F2, beta, Tsyn, pw_cols, cv_cols)
        if self.cpos is not None:
            # the coupling's own torque |X_c k_c(1 + iκ)|, X_c = F A_c/(1 + Δ g_c)
            Tc = self._lg("FAkc", li, p) * (np.abs(sc) * abs(k.arm[self.cpos]))[:, None]
            Tc /= np.abs(den)                                                 # (n, O)
            Tsyn[:, self.cpos] = Tc.sum(axis=1)
        av_cvib = [Tc if v is None else v for v in av_cvib]
        u = self._checks(n, p, li, Tsyn, av_cvib, xpow2, kcs, kc1, kap, ang)
        out = np.empty_like(u)
        out[order] = u
        return out

    def _gram_numpy(self, p, up, cs, first, F2, beta, Tsyn, pw_cols, cv_cols):
        """The Gram stage in numpy (the reference): items sorted by stored speed (``up``: the
        speeds, ``cs`` their item counts, ``first`` their first item), one matrix product per
        stored speed and order for all its items; fills ``Tsyn``'s Gram elements and returns the
        angles, the power elements' squared deflections and the vibratory-torque amplitudes."""
        A = self.arr
        n, O = p.size, self.O
        coef = np.empty((n, O, 4))
        np.multiply(F2, -2.0 * beta.real, out=coef[..., 1])
        np.multiply(F2, 2.0 * beta.imag, out=coef[..., 2])
        coef[..., 0] = F2
        np.multiply(F2, beta.real ** 2 + beta.imag ** 2, out=coef[..., 3])
        gel, nsq, nge = self._gel, self._nsq, len(self._gel)
        SM = np.empty((n, nsq))                                               # the order sums
        xpow2 = [np.empty((n, O)) for _ in pw_cols]
        av_cvib = [None if col is None else np.empty((n, O)) for col in cv_cols]
        gram = A["gram"]
        bounds = np.flatnonzero(np.r_[True, cs[1:] != cs[:-1], True])         # runs of equal counts
        for g0, g1 in zip(bounds[:-1], bounds[1:]):
            m = int(cs[g0])
            step = max(1, GEMM_ITEMS // m)
            for a in range(g0, g1, step):
                G = min(step, g1 - a)
                r0, r1 = first[a], first[a] + G * m                           # its items
                # (G, O, m, 4) view: the inner (m, 4) matrices have a row stride (no copy needed)
                cf = coef[r0:r1].reshape(G, m, O, 4).transpose(0, 2, 1, 3)
                u0 = up[a]
                # the stored rows of the G speeds: a view where they are consecutive in the store
                # (the initial grid, runs of refinement speeds), else a gathered copy
                gs = gram[u0:u0 + G] if up[a + G - 1] - u0 == G - 1 else gram[up[a:a + G]]
                out = np.matmul(cf, gs)                                       # (G, O, m, ncol)
                for q, col in enumerate(pw_cols):                             # (G, O, m) into (G, m, O)
                    np.maximum(out[..., col], 0.0, out=xpow2[q][r0:r1].reshape(G, m, O).transpose(0, 2, 1))
                amp = out                       # the power columns were taken: one contiguous root
                with np.errstate(invalid="ignore"):
                    np.sqrt(amp, out=amp)
                sm = SM[r0:r1].reshape(G, m, nsq)
                np.sum(amp[..., :nsq], axis=1, out=sm)                        # over the orders
                if np.isnan(sm).any():                                        # rounding below 0
                    amp = np.sqrt(np.maximum(np.matmul(cf, gs)[..., :nsq], 0.0))
                    np.sum(amp, axis=1, out=sm)
                for q, col in enumerate(cv_cols):
                    if col is not None:
                        av_cvib[q][r0:r1] = amp[..., col].transpose(0, 2, 1).reshape(-1, O)
        Tsyn[:, gel] = SM[:, :nge]
        ang = SM[:, nge:]
        return ang, xpow2, av_cvib

    def _items(self, p, c, lpos, tab):
        """:meth:`utilisations` of items at store points ``p`` of cases ``c`` (n_checks, n)."""
        k = self.ker
        A, lt = self.arr, self.lt
        n = p.size
        li = lpos[c]
        # per (item, order): spectra, the sample's coupling, the rank-1 factor α, small columns
        F = self._lg("F", li, p)                                                    # (n, O)
        Yq = A["Aq"][p] * F[..., None]                                        # (n, O, nq)
        thr = []
        for t in tab["throws"]:
            sel = np.flatnonzero(tab["nz"][c, t])
            if sel.size:
                cf = lt["FD"][li[sel], p[sel]] * tab["ct"][c[sel], :, t]        # γ_t (m, O)
                Yq[sel] += cf[..., None] * A[("y0q", t)][p[sel]]
                thr.append((t, sel, cf))
        kov = tab["kap"][c]
        kap = np.where(np.isnan(kov), self._lg("K", li, p), kov)                    # (n,)
        kcs = tab["k_cs"][c]
        w = A["w"][p]                                                         # (n, O)
        kc1 = A["kc1"][p]
        zc = kcs[:, None] * kc1 * (1.0 + 1j * kap)[:, None]                   # k_c(ω)(1 + iκ)
        D = zc - (self.k_ref + 1j * w * self.c_ref)
        g = A["gq"][p]                                                        # (n, O, nq)
        yc, gc = Yq[..., -1], g[..., -1]
        alpha = D * yc / (1.0 + D * gc)
        Xq = Yq - alpha[..., None] * g
        cpos = self.cpos
        if cpos is not None:
            tc = (yc - alpha * gc) * zc * k.arm[cpos]                          # coupling torque (n, O)
        # element torques T = F·zA + Σ γ_t zy0_t − α zg, |T| summed over orders (blocks in cache)
        ne, O = self.ne, self.O
        nb = BLOCK_ITEMS
        bT = np.empty((nb, O, ne), complex)
        bG = np.empty((nb, O, ne), complex)
        bR = np.empty((nb, O, ne))
        Tsyn = np.empty((n, ne))
        cv = [k.pos[e] for (_, e, _, _, _) in self.cvib]
        aC = np.empty((len(cv), n, O)) if cv else None
        sum_syn = k.synthesis == "sum"
        zA, zg = A["zA"], A["zg"]
        for a in range(0, n, nb):
            b = min(n, a + nb)
            m = b - a
            pb = p[a:b]
            T, G, R = bT[:m], bG[:m], bR[:m]
            np.take(zA, pb, axis=0, out=T)
            np.multiply(T, F[a:b, :, None], out=T)
            for t, sel, cf in thr:
                s2 = sel[(sel >= a) & (sel < b)]
                if s2.size:
                    j = np.searchsorted(sel, s2)
                    T[s2 - a] += cf[j, :, None] * A[("zy0", t)][p[s2]]
            np.take(zg, pb, axis=0, out=G)
            np.multiply(G, alpha[a:b, :, None], out=G)
            np.subtract(T, G, out=T)
            if cpos is not None:
                T[..., cpos] = tc[a:b]
            if sum_syn:
                np.abs(T, out=R)
                np.add.reduce(R, axis=1, out=Tsyn[a:b])
                for q, e in enumerate(cv):
                    aC[q, a:b] = R[..., e]
            else:
                Tsyn[a:b] = k._synth(np.transpose(T, (1, 0, 2)))
                for q, e in enumerate(cv):
                    aC[q, a:b] = np.abs(T[..., e])
        xpow2 = [np.abs(Xq[..., k.q_pos[pe]]) ** 2 for pe in k.power_e]
        if k.k_angle:
            xa = self._angle_cols(Xq)                                         # (n, O, nA)
            ang = np.abs(xa).sum(axis=1) if sum_syn else k._synth(np.transpose(xa, (1, 0, 2)))
        else:
            ang = None
        return self._checks(n, p, li, Tsyn, list(aC) if cv else [], xpow2, kcs, kc1, kap, ang)

    # ------------------------------------------------------------------ refinement
    def maxima(self, cases, chunk: int = CHUNK_CASES, speeds: bool = False):
        """Largest utilisation of every check over each case's refined speeds, ``(C, n_checks)``
        (non-finite utilisations count as inf), and the number of refined speeds per case
        (``speeds``: and a list of each case's refined speeds, sorted — the rule's decisions)."""
        from threadpoolctl import threadpool_limits
        cases = list(cases)
        C = len(cases)
        out = np.empty((C, self.nchk))
        npts = np.zeros(C, dtype=int)
        S = []
        with threadpool_limits(1):          # small products: BLAS threads would only spin
            for a in range(0, C, chunk):
                part = cases[a:a + chunk]
                r, npts[a:a + len(part)], (s, cid) = self._refine(part)
                out[a:a + len(part), self._perm] = r
                if speeds:
                    o = np.lexsort((s, cid))
                    S += np.split(s[o], np.cumsum(np.bincount(cid, minlength=len(part)))[:-1])
        return (out, npts, S) if speeds else (out, npts)

    def _refine(self, cases):
        """:func:`~torsionlab.assessment.core._refine_sets` over ``cases`` on one pool of points.

        The points of all cases are kept in one pool (append-only) with their left and right
        neighbours; a step tests only the points whose neighbours changed (the new points and
        the two ends of each split interval) — a point whose neighbours did not change cannot
        become a candidate, since the maxima (the candidate thresholds) only grow — except in a
        case where a check's maximum became positive (then every point of the case is tested).
        """
        tab = self._case_table(cases)
        C, S0 = len(cases), self.grid.size
        nchk = self.nchk
        n = C * S0
        cap = 3 * n
        s = np.empty(cap)
        cid = np.empty(cap, dtype=int)
        left = np.empty(cap, dtype=int)
        right = np.empty(cap, dtype=int)
        U = np.empty((cap, nchk))
        s[:n] = np.tile(self.grid, C)
        cid[:n] = np.repeat(np.arange(C), S0)
        left[:n] = np.arange(n) - 1
        right[:n] = np.arange(n) + 1
        first = np.arange(C) * S0
        left[first] = -1
        right[first + S0 - 1] = -1
        u0 = self.utilisations(s[:n], cid[:n], tab, out=U[:n])
        umax, res = _seg_max(u0, first)                                      # (C, nchk) each
        del u0
        npts = np.full(C, S0)
        active = np.ones(C, bool)
        prev = None
        ok_prev = None
        test = np.arange(n)
        for _ in range(self.max_iter):
            ok = np.isfinite(umax) & (umax > 0)
            if prev is not None:
                ch = np.abs(umax - prev) / np.maximum(np.abs(umax), 1e-300)
                fin = np.isfinite(ch)
                active &= fin.any(axis=1) & ~(np.where(fin, ch, -np.inf).max(axis=1) < self.tol)
                flip = active & (ok & ~ok_prev).any(axis=1)
                if flip.any():
                    test = np.union1d(test, np.flatnonzero(flip[cid[:n]]))
            prev, ok_prev = umax.copy(), ok
            t = test[active[cid[test]]]
            t = t[(left[t] >= 0) & (right[t] >= 0)]
            thr = np.where(ok, self.frac * umax, np.nan)                      # no candidate where not ok
            # a candidate: u >= left, u >= right and u >= thr in some check, i.e. u >= their
            # maximum (a NaN among them, as the NaN threshold, fails both forms)
            if self.accel == "numba":
                cand = t[_peaks_numba()(U, t, left, right, cid, thr)]
            else:
                bar = U[left[t]]
                np.maximum(bar, U[right[t]], out=bar)
                np.maximum(bar, thr[cid[t]], out=bar)
                with np.errstate(invalid="ignore"):
                    m = (U[t] >= bar).any(axis=1)
                cand = t[m]
            # the two midpoints of each candidate (an interval by its left end), rounded to 1e-9
            mk = np.zeros(n, bool)
            mk[left[cand]] = True
            mk[cand] = True
            ga = np.flatnonzero(mk)
            gb = right[ga]
            x = np.round(0.5 * (s[ga] + s[gb]), 9)
            keep = (x != s[ga]) & (x != s[gb])                                 # not already a speed
            ga, gb, x = ga[keep], gb[keep], x[keep]
            nc = cid[ga]
            o = np.argsort(nc, kind="stable")                                 # new points by case
            ga, gb, x, nc = ga[o], gb[o], x[o], nc[o]
            has = np.zeros(C, bool)
            has[nc] = True
            active &= has
            if not active.any():
                break
            M = x.size
            if n + M > cap:
                cap = max(2 * cap, n + M)
                s, cid, left, right = (np.concatenate([v[:n], np.empty(cap - n, v.dtype)])
                                       for v in (s, cid, left, right))
                U2 = np.empty((cap, nchk))
                U2[:n] = U[:n]
                U = U2
            new = np.arange(n, n + M)
            s[new], cid[new], left[new], right[new] = x, nc, ga, gb
            right[ga] = new
            left[gb] = new
            un = self.utilisations(x, nc, tab, out=U[n:n + M])
            n += M
            st = np.flatnonzero(np.r_[True, nc[1:] != nc[:-1]])
            cs = nc[st]
            m1, m2 = _seg_max(un, st)
            umax[cs] = np.maximum(umax[cs], m1)
            res[cs] = np.maximum(res[cs], m2)
            npts += np.bincount(nc, minlength=C)
            mk = np.zeros(n, bool)
            mk[new] = True
            mk[ga] = True
            mk[gb] = True
            test = np.flatnonzero(mk)
        return res, npts, (s[:n], cid[:n])
