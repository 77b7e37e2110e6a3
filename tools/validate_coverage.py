"""Long coverage run of the amplitude-point identification (issue 13), one condition.

The loop of ``tests/test_identification_statistics.py::test_coverage_per_condition`` (same
designs, seeds ``10000 + s``, ``hb_fit(..., branch="follow")``) with one JSON line per seed
(intervals of f0, ζ, α, the interval method, the time per fit), so that a run can be
stopped and resumed (``--start``) and partial runs combined (``--base 50000``: the
development seeds, for developing without touching the validation seeds); ``--summary`` prints seeds,
not identified, coverage with the two-sided binomial p-value against 0.95 and the mean
interval widths of every JSONL file given.

    nice -n 19 .venv/bin/python tools/validate_coverage.py run noise10 --n 2000 \
        --out /tmp/coverage_noise10.jsonl
    .venv/bin/python tools/validate_coverage.py summary data/bench/coverage/*.jsonl.gz
"""
from __future__ import annotations

import argparse
import gzip
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

KEYS = ("natural_frequency_hz", "damping_ratio", "alpha")


def run(cond, start, n, out, intervals, base=10_000):
    from test_identification_statistics import W0, _design  # the test's own designs

    from torsionlab.identification.compare import noisy_amplitudes
    from torsionlab.identification.harmonic_balance import hb_fit
    w, a, mu, alpha, noise = _design(cond)
    truth = {"natural_frequency_hz": W0 / (2 * np.pi), "damping_ratio": mu / W0, "alpha": alpha}
    with open(out, "a") as fh:
        for s in range(start, start + n):
            t = time.perf_counter()
            tc = time.process_time()
            rec = {"condition": cond, "seed": base + s, "intervals": intervals}
            try:
                h = hb_fit(w, noisy_amplitudes(a, noise, base + s), branch="follow",
                           intervals=intervals)
                d = h.to_dict()
                rec["not_identified"] = sorted(k for k in KEYS if d[k] is None)
                rec["ci"] = {k: d["confidence_intervals"][k] for k in KEYS}
                rec["value"] = {k: d[k] for k in KEYS}
                rec["method"] = sorted({v for k, v in h.interval_method.items()
                                        if isinstance(v, str)})
            except Exception as e:  # noqa: BLE001 - a failed fit counts as not identified
                rec["not_identified"] = list(KEYS)
                rec["error"] = f"{type(e).__name__}: {e}"
            rec["truth"] = truth
            rec["seconds"] = round(time.perf_counter() - t, 4)
            rec["cpu_seconds"] = round(time.process_time() - tc, 4)
            fh.write(json.dumps(rec) + "\n")
            fh.flush()


def summary(files):
    """One JSON line per condition over all files given (a seed counted once)."""
    from scipy.stats import binomtest
    by_cond = {}
    for f in files:
        opener = gzip.open if str(f).endswith(".gz") else open
        for x in opener(f, "rt"):
            if x.strip():
                r = json.loads(x)
                by_cond.setdefault(r["condition"], {}).setdefault(r["seed"], r)
    for cond, per_seed in by_cond.items():
        recs = [per_seed[k] for k in sorted(per_seed)]
        seeds = sorted(per_seed)
        runs, lo = [], seeds[0]
        for a_, b_ in zip(seeds, seeds[1:] + [None]):
            if b_ != a_ + 1:
                runs.append(f"{lo}-{a_}")
                lo = b_
        ok = [r for r in recs if not r["not_identified"]]
        line = {"condition": cond, "seeds": len(seeds), "seed_ranges": runs,
                "not_identified": len(recs) - len(ok),
                "profile": sum(any("profile" in m for m in r.get("method", [])) for r in ok),
                "seconds_per_fit": round(float(np.mean([r["seconds"] for r in recs])), 3)}
        if all("cpu_seconds" in r for r in recs):
            line["cpu_seconds_per_fit"] = round(float(np.mean([r["cpu_seconds"] for r in recs])), 3)
        for k in KEYS:
            hits = sum(r["ci"][k][0] <= r["truth"][k] <= r["ci"][k][1] for r in ok)
            wid = [r["ci"][k][1] - r["ci"][k][0] for r in ok]
            rel = [(r["ci"][k][1] - r["ci"][k][0]) / abs(r["truth"][k]) for r in ok]
            line[k] = {"coverage": round(hits / len(ok), 4), "hits": hits, "n": len(ok),
                       "p": float(f"{binomtest(hits, len(ok), 0.95).pvalue:.3g}"),
                       "mean_width": float(f"{np.mean(wid):.4g}"),
                       "mean_rel_width": float(f"{np.mean(rel):.4g}")}
        print(json.dumps(line))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("condition")
    r.add_argument("--start", type=int, default=0)
    r.add_argument("--n", type=int, default=2000)
    r.add_argument("--out", required=True)
    r.add_argument("--intervals", default="auto")
    r.add_argument("--base", type=int, default=10_000,
                   help="seed offset: 10000 validation (default), 50000 development")
    s = sub.add_parser("summary")
    s.add_argument("files", nargs="+")
    a = ap.parse_args(argv)
    if a.cmd == "run":
        run(a.condition, a.start, a.n, a.out, a.intervals, a.base)
    else:
        summary(a.files)
    return 0


if __name__ == "__main__":
    sys.exit(main())
