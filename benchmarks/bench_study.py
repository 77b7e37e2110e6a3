"""Tolerance-study throughput: samples per second of the gear-6 assessment (issue 16).

The evaluator is :class:`torsionlab.studies.assessment_evaluator.AssessmentEvaluator` (gear 6,
full load, 400 speeds, the assessment's adaptive refinement, every counted check). Cases:

* coupling parameters only (k_cs, κ): one store of base products per process, a batch of samples
  is one vectorised evaluation (:class:`torsionlab.assessment.sample_kernel.SampleKernel`: Gram
  form of the rank-1 coupling update, the refinement rule on flat arrays); also through the
  reference path (``fast=False``, ``_refine_sets`` on the kernel) for the ratio;
* coupling parameters and per-cylinder excitation scatter (gain, phase of each of the 12
  cylinders): the same store, per-throw terms per sample;
* an inertia varies too (J7): a rebuilt model and a new modal base per sample.

Each is timed in this process after a warm-up batch (one BLAS thread): wall and CPU (process)
time per sample; the CPU time is the per-core figure on a shared machine. The coupling-only case
also runs ``--samples`` samples on a local pool of 1 and 2 spawned workers (the study runner;
worker set-up included), with the workers' CPU time and peak resident memory
(``RUSAGE_CHILDREN``), and the in-process run records the resident memory after every batch (a
long run must not grow). Target (issue 16): >= 200 samples/s per core (<= 5 ms CPU per sample)
where only coupling parameters vary. The load average is printed with every figure.

The coupling-only case runs on both kernels of the sample kernel's Gram stage where numba is
installed (``--kernel``): ``numpy`` (the reference) and ``numba`` (the optional ``fast`` extra).

Usage: ``python benchmarks/bench_study.py [--samples N] [--batch B] [--case ...] [--kernel ...]``; ``--samples``
sets the coupling-only and pooled sample counts (default 1000; the issue's figure is
``--samples 10000``); the reference, scatter and inertia cases scale with it (1/10, 1/20, 1/100,
at least 4). Misfire and scatter cases and samples with their own base take the reference path
(faster there).
"""
from __future__ import annotations

import argparse
import os
import resource
import time

from _bench import ROOT, load, machine

import numpy as np
import pandas as pd

from torsionlab.studies import local_executor, run_batches
from torsionlab.assessment.sample_kernel import numba_available
from torsionlab.studies.assessment_evaluator import AssessmentEvaluator

MODEL = ROOT / "data" / "paper_powertrain.yaml"
N_COUPLING = 1000
BATCH = 250
TARGET = 200.0          # samples/s per core


def samples(ev, n, kind, seed=1):
    rng = np.random.default_rng(seed)
    k0 = ev.nominal("K7.static_stiffness")
    d = {"K7.static_stiffness": k0 * (1.0 + 0.08 * rng.standard_normal(n)),
         "K7.kappa": rng.uniform(0.05, 0.10, n)}
    if kind == "scatter":
        for c in ev.cylinder_names:
            d[f"excitation.gain.{c}"] = 1.0 + 0.05 * rng.standard_normal(n)
        for c in ev.cylinder_names:
            d[f"excitation.phase_deg.{c}"] = 1.0 * rng.standard_normal(n)
    if kind == "inertia":
        d["J7.inertia"] = ev.nominal("J7.inertia") * (1.0 + 0.03 * rng.standard_normal(n))
    return pd.DataFrame(d)


def rss_mb() -> float:
    """Resident memory of this process now [MB]."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2 ** 20


def in_process(ev, inputs, batch=BATCH, trace=False):
    """(samples/s wall, CPU ms per sample, RSS after each batch [MB])."""
    rss = []
    t0, c0 = time.perf_counter(), time.process_time()
    for a in range(0, len(inputs), batch):
        ev(inputs.iloc[a:a + batch].reset_index(drop=True))
        if trace:
            rss.append(rss_mb())
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return len(inputs) / wall, 1e3 * cpu / len(inputs), rss


def vmhwm_mb() -> float:
    """Peak resident memory of this process since its start (``VmHWM``, reset by exec) [MB]."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    return float("nan")


class _Probe(AssessmentEvaluator):
    """The evaluator, reporting the worker's peak resident memory with every batch."""

    def __call__(self, inputs):
        df = super().__call__(inputs)
        df["_vmhwm_mb"] = vmhwm_mb()
        return df


def pooled(inputs, workers, batch=BATCH, progress=False, kernel="numpy"):
    """(samples/s wall, workers' CPU ms per sample, largest worker's peak RSS [MB])."""
    ev = _Probe(str(MODEL), "6", "full", n_speeds=400, kernel=kernel)
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    with local_executor(workers) as pool:
        out = run_batches(ev, inputs, batch_size=batch, executor=pool, progress=progress)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime + r1.ru_stime) - (r0.ru_utime + r0.ru_stime)
    return len(inputs) / wall, 1e3 * cpu / len(inputs), float(out["_vmhwm_mb"].max())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=N_COUPLING,
                    help=f"coupling-only and pooled samples (default {N_COUPLING}; the issue: 10000)")
    ap.add_argument("--batch", type=int, default=BATCH, help=f"samples per task (default {BATCH})")
    ap.add_argument("--case", choices=("coupling", "reference", "scatter", "inertia", "pool", "all"),
                    default="all")
    ap.add_argument("--kernel", choices=("numpy", "numba", "both"), default="both",
                    help="the sample kernel's Gram stage (default both: numpy, the reference, and numba "
                         "where installed; the pool runs the fastest)")
    args = ap.parse_args(argv)
    if args.samples < 1 or args.batch < 1:
        ap.error("--samples and --batch must be at least 1")
    counts = {"coupling": args.samples, "reference": max(4, args.samples // 10),
              "scatter": max(4, args.samples // 20), "inertia": max(4, args.samples // 100)}
    kernels = ["numpy", "numba"] if args.kernel == "both" else [args.kernel]
    if "numba" in kernels and not numba_available():
        if args.kernel == "numba":
            ap.error("--kernel numba needs numba (pip install -e '.[fast]')")
        kernels.remove("numba")
        print("numba not installed: the numpy kernel only (pip install -e '.[fast]' for both)")
    print(machine())
    evs = {}
    for kern in kernels:
        evs[kern] = AssessmentEvaluator(str(MODEL), "6", "full", n_speeds=400, kernel=kern)
        evs[kern](samples(evs[kern], 64, "coupling", seed=0))              # warm-up: base, store, compile
    ev = evs[kernels[0]]
    runs = [(kind, kern) for kind in counts for kern in (kernels if kind == "coupling" else kernels[:1])]
    for kind, kern in runs:
        n = counts[kind]
        if args.case not in ("all", kind):
            continue
        inputs = samples(ev, n, "coupling" if kind == "reference" else kind)
        run = evs[kern]
        if kind == "scatter":
            ev(samples(ev, 4, "scatter", seed=0))                         # warm-up: per-throw store
        if kind == "reference":
            run = AssessmentEvaluator(str(MODEL), "6", "full", n_speeds=400, fast=False)
            run(samples(ev, 64, "coupling", seed=0))
        wall, cpu_ms, rss = in_process(run, inputs, args.batch, trace=kind == "coupling")
        label = {"coupling": f"coupling only (k_cs, kappa), {kern} kernel",
                 "reference": "coupling only, reference path (fast=False)",
                 "scatter": "coupling + excitation scatter (12 gains, 12 phases)",
                 "inertia": "with an inertia (J7): a new base per sample"}[kind]
        target = ""
        if kind == "coupling":
            target = (f"; per core {1e3 / cpu_ms:.0f} samples/s, target {TARGET:.0f}: "
                      f"{'met' if 1e3 / cpu_ms >= TARGET else 'NOT met'}")
        print(f"gear-6 assessment, full load, 400 speeds, {label}: {wall:.1f} samples/s wall, "
              f"{cpu_ms:.2f} ms CPU per sample, {n} samples in this process ({load()}){target}")
        if rss:
            print(f"  resident memory after batch 1 / {len(rss) // 2} / {len(rss)} of {args.batch}: "
                  f"{rss[0]:.0f} / {rss[len(rss) // 2 - 1 if len(rss) > 1 else 0]:.0f} / {rss[-1]:.0f} MB "
                  f"(peak {max(rss):.0f} MB; store {run.sample_kernel().nbytes / 2 ** 20:.0f} MB, "
                  f"{run.sample_kernel().n} speeds, {run.sample_kernel().resets} resets)")
    if args.case not in ("all", "pool"):
        return 0
    inputs = samples(ev, args.samples, "coupling", seed=2)
    show = args.samples >= 2000  # a progress line on long runs
    for kern in kernels:
        res = {}
        for w in (1, 2):
            res[w] = pooled(inputs, w, args.batch, show, kern)
            r, cpu_ms, peak = res[w]
            print(f"coupling only, {kern} kernel, {args.samples} samples on a local pool of {w} worker(s) "
                  f"(incl. worker set-up): {r:.1f} samples/s wall, {cpu_ms:.2f} ms worker CPU per sample "
                  f"({1e3 / cpu_ms:.0f} samples/s per core), largest worker peak RSS {peak:.0f} MB ({load()})")
        print(f"{kern} kernel: scaling 1 -> 2 workers: {res[2][0] / res[1][0]:.2f}x ({load()})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
