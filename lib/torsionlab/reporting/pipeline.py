"""Papermill report pipeline: every notebook of one gear → ``reports/gear<g>/``.

:func:`build_report` runs each notebook ``notebooks/[0-9][0-9]_*.ipynb`` with
papermill for one gear of one model and writes, into a temporary sibling of
the target folder::

    notebooks/<nb>.ipynb     executed notebooks (papermill output)
    html/<nb>.html           one HTML per notebook (code hidden)
    report.html              combined report (document.py): cover with document control and the
                             study configuration, every notebook, appendices from the data files;
                             self-contained (images embedded, MathJax 3 inlined)
    report.pdf               the combined report printed by headless Chromium (A4)
    index.html               landing page linking all of the above
    figures/<name>.png|.svg  every figure the notebooks saved (nbtools.save_figure)
    tables/<name>.csv        every table the notebooks saved (nbtools.save_table)
    manifest.json            inputs (with SHA-256), parameters, package versions,
                             git commit, timings, outputs
    logs/<nb>.log            the kernel's stderr of each notebook

The notebooks run on ``workers`` pool processes, longest first; each worker keeps one
kernel (started, with the common imports, while the build prepares its jobs) and gives every
notebook a fresh namespace in it. Figures are laid out once and rendered once per format.

Only when everything succeeded is the temporary folder moved onto the target,
so a failing notebook never replaces the last good report (the failed build
is kept in ``<target>.failed/`` for inspection).

Contracts with the notebooks
----------------------------
* a cell tagged ``parameters``; the pipeline injects only the names it
  declares (:func:`papermill.inspect_notebook`): ``gear`` (the gear id as a
  string), ``model_file`` (absolute path) and ``output_dir`` (absolute path of
  a per-notebook folder whose ``figures/`` and ``tables/`` are merged into the
  report), plus any user overrides (``parameters=``) the notebook declares;
* notebooks save figures and tables only through
  :func:`torsionlab.reporting.nbtools.save_figure`/``save_table`` (or ``show_figure``/
  ``show_table``, which also show them captioned); a notebook that declares ``study``
  receives the one resolved study configuration of the report (:mod:`.study`);
* cells tagged ``remove-cell`` (nbval checks) are not in the HTML/PDF; a check cell that
  is also tagged ``report-skip`` (:data:`REPORT_SKIP_TAG`: it only checks, binds nothing a later
  cell reads — ``tests/test_report_notebooks.py`` checks that) is not even executed by the
  report build: nbval still runs and compares it;
* a markdown cell tagged ``paper-train`` (:data:`PAPER_TRAIN_TAG`) is prose about the paper's
  train: it is left out of the report of a model that is not a reconstruction of it
  (:func:`is_paper_train`: no ``roles.gearbox_shafts``/``twist_points``).

The gear is validated (model loaded, ``Powertrain.gear(g)``) before any kernel
starts, so a bad gear fails in about a second with the list of valid gears.
"""
from __future__ import annotations

import concurrent.futures as cf
import contextlib
import datetime as _dt
import hashlib
import json
import multiprocessing
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

from .._validate import check_gear_id
from ..errors import TorsionlabError
from . import lifecycle
from .nbtools import repo_root

#: jsonschema (imported by nbformat and papermill) loads the optional IRI-syntax checker
#: ``rfc3987_syntax`` when it is installed, which builds a lark grammar on import: 1.8 s CPU
#: in every process of a build (the build itself and each worker, before its kernel can
#: start). nbformat validates without a format checker and its schema has no IRI formats,
#: so the report's processes do without that module (``None`` in ``sys.modules`` makes
#: jsonschema's guarded import fail as if it were not installed). Set before any import of
#: nbformat; without effect when jsonschema is already loaded.
if "jsonschema" not in sys.modules:
    sys.modules.setdefault("rfc3987_syntax", None)

__all__ = ["ReportError", "NotebookFailed", "discover_notebooks", "check_gear",
           "notebook_parameters", "build_report", "export_html", "print_pdf", "Chromium",
           "collect_paper_figures", "PAPER_FIGURES", "NOTEBOOK_GLOB"]

#: Which files in a notebooks folder are report notebooks.
NOTEBOOK_GLOB = "[0-9][0-9]_*.ipynb"
#: Cell tag of a self-check that only nbval executes (the report build leaves it out; it must
#: also be tagged ``remove-cell`` and bind no name a later cell uses).
REPORT_SKIP_TAG = "report-skip"
#: Tag of a markdown cell whose prose is about the paper's train (its track drives, K7, J22, ...):
#: left out of the report of a model that is not a reconstruction of it (:func:`is_paper_train`).
PAPER_TRAIN_TAG = "paper-train"
#: The paper-only roles (data/README.md "Roles") that mark a reconstruction of the paper's train.
PAPER_ROLES = ("gearbox_shafts", "twist_points")
TEMPLATES = Path(__file__).resolve().parent / "templates"
#: Parameters the pipeline sets itself (when the notebook declares them). ``model_path`` and
#: ``out_dir`` are the tolerance notebook's names for the model and the output folder
#: (contract 3), ``study_path`` its study file.
PIPELINE_PARAMETERS = ("gear", "model_file", "output_dir", "study", "model_path", "out_dir",
                       "study_path")
#: Notebooks in the report only when a study file is given (``build_report(tolerance_study=...)``,
#: ``--study FILE``, ``make report STUDY=FILE``); they receive it as ``study_path``. Without a
#: study file the report is the same as without these notebooks.
STUDY_NOTEBOOKS = ("70_tolerance.ipynb",)
#: Distributions whose versions go into the manifest.
VERSIONED_PACKAGES = ("torsionlab", "numpy", "scipy", "pandas", "matplotlib", "control", "pyyaml",
                      "papermill", "nbconvert", "nbclient", "nbformat", "ipykernel", "jupyter_client",
                      "opentorsion")

#: Paper figure numbers of figures whose names do not start with ``figNN``
#: (regular expressions searched in the figure name; first match wins).
PAPER_FIGURES: dict[str, int] = {
    r"train_diagram|dynamics_model|model_diagram": 8,
    r"mesh_stiffness": 4,
    r"single_cylinder|cylinder_torque": 5,
    r"engine_(output_)?torque|engine_spectrum|excitation_spectrum|torque_spectrum|engine_orders": 6,
    r"natural_frequency_vs|frequency_sweep|coupling_stiffness_sweep": 9,
    r"(?<!sensitivity_)max(imum)?_(working_)?stress|shaft_stress": 10,
    r"additional_(torsional_)?angle|twist_vs|additional_twist": 11,
    r"sensitivit.*k_?7|k7_sensitivit": 12,
    r"most_sensitive": 13,
    r"fitting_curve|frf_fit|frequency_response_fit": 16,
    r"damping_coefficient|damping_vs|recogni[sz]ed_damping": 17,
    r"identified_stiffness|stiffness_vs_angle|recogni[sz]ed_stiffness": 18,
    r"comparison|test_vs_sim": 19,
}
_FIG_NUMBER = re.compile(r"^fig(?:ure)?[_-]?0*(\d+)", re.IGNORECASE)


class ReportError(TorsionlabError):
    """The report cannot be built (bad gear, missing tool, failing notebook)."""


class NotebookFailed(ReportError):
    """A notebook raised while executing; ``str()`` names the notebook and the cell."""

    def __init__(self, message: str, *, notebook: str, failed_dir: Path | None = None,
                 details: Mapping | None = None):
        self.notebook = notebook
        self.failed_dir = failed_dir
        self.details = dict(details or {})
        super().__init__(message)


# ----------------------------------------------------------------------------- helpers
def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _rel(path: Path) -> str:
    """``path`` relative to the repository root when inside it, else absolute."""
    path = Path(path).resolve()
    try:
        return str(path.relative_to(repo_root()))
    except ValueError:
        return str(path)


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(["git", *args], cwd=repo_root(), capture_output=True, text=True,
                             timeout=10)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def _versions() -> dict[str, str | None]:
    from importlib import metadata
    out: dict[str, str | None] = {"python": platform.python_version()}
    for name in VERSIONED_PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def _jsonable(value):
    """Parameters as JSON (numpy scalars/arrays, tuples, paths)."""
    try:
        json.dumps(value)
        return value
    except TypeError:
        if isinstance(value, (list, tuple)):
            return [_jsonable(v) for v in value]
        if isinstance(value, dict):
            return {str(k): _jsonable(v) for k, v in value.items()}
        if hasattr(value, "tolist"):
            return value.tolist()
        return str(value)


# --------------------------------------------------------------------------- discovery
def discover_notebooks(notebooks_dir: str | os.PathLike | None = None,
                       with_study: bool = False) -> list[Path]:
    """Report notebooks ``[0-9][0-9]_*.ipynb`` in ``notebooks_dir``, sorted by name.

    Parameters
    ----------
    notebooks_dir : path, optional
        Default: ``<repo>/notebooks``.
    with_study : bool
        Include the :data:`STUDY_NOTEBOOKS` (only when the report is given a study file).

    Raises
    ------
    ReportError
        If the folder does not exist or holds no report notebook.
    """
    d = Path(notebooks_dir) if notebooks_dir else repo_root() / "notebooks"
    if not d.is_dir():
        raise ReportError("notebooks folder not found", source=str(d))
    found = sorted(p for p in d.glob(NOTEBOOK_GLOB) if p.is_file()
                   and (with_study or p.name not in STUDY_NOTEBOOKS))
    from .document import SUMMARY_NOTEBOOK, SUMMARY_NOTEBOOK_ENABLED
    if not SUMMARY_NOTEBOOK_ENABLED:  # the executive summary waits for the assessment API
        found = [p for p in found if p.name != SUMMARY_NOTEBOOK]
    if not found:
        raise ReportError(f"no notebooks matching {NOTEBOOK_GLOB}", source=str(d))
    return found


def check_gear(model: str | os.PathLike, gear) -> tuple[Any, str | None]:
    """Load ``model`` and validate ``gear`` against its gear table (no kernel involved).

    Parameters
    ----------
    model : path
        Model file (relative paths against the repository root, then the cwd).
    gear : str or None
        Gear id; ``None``/``""`` only for a model without a gear table.

    Returns
    -------
    (Powertrain, str or None)
        The model and the normalised gear id (``"r"`` → ``"R"``).

    Raises
    ------
    torsionlab.errors.TorsionlabError
        ``GearError`` listing the valid gears, or ``ModelError`` for a missing
        or invalid model file.
    """
    from ..model import load_model
    if gear not in (None, ""):
        check_gear_id(gear, field="--gear")  # before anything: gear ids become paths and HTML
    path = _resolve_model(model)
    pt = load_model(path)
    for g in pt.gear_ids:  # every id is shown in the report; the model loader checks too
        check_gear_id(g, source=str(path), field=f"gears.{g}")
    entry = pt.gear(None if gear in (None, "") else str(gear))
    return pt, (entry.id if entry is not None else None)


def _resolve_model(model) -> Path:
    p = Path(model)
    if not p.is_absolute():
        cand = repo_root() / p
        p = cand if cand.exists() or not p.exists() else p.resolve()
    if not p.exists():
        raise ReportError("model file not found", source=str(model))
    return p.resolve()


def _resolve_study_file(path) -> Path:
    """The tolerance study file, resolved like the model and validated (one-line error)."""
    p = Path(path)
    if not p.is_absolute():
        cand = repo_root() / p
        p = cand if cand.exists() or not p.exists() else p.resolve()
    if not p.is_file():
        raise ReportError("study file not found", field="--study", source=str(path))
    from ..studies.spec import load_study
    load_study(p)  # a bad study file fails here, before any kernel starts
    return p.resolve()


def notebook_parameters(path: str | os.PathLike) -> dict[str, Any]:
    """The parameters a notebook declares (name → default, as papermill infers them)."""
    import ast

    import papermill
    out = {}
    for name, info in papermill.inspect_notebook(str(path)).items():
        default = info.get("default")
        try:
            out[name] = ast.literal_eval(default) if isinstance(default, str) else default
        except (ValueError, SyntaxError):
            out[name] = default  # an expression (e.g. np.geomspace(...)): keep its source
    return out


def unparsed_parameters(path: str | os.PathLike, declared: Mapping[str, Any]) -> list[str]:
    """Names assigned in the ``parameters`` cell that papermill could not parse.

    Papermill skips (with a log warning) a line it cannot parse, e.g. one whose
    comment contains ``=``; such a parameter would silently not be injected.
    """
    import nbformat
    nb = nbformat.read(str(path), as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code" and "parameters" in cell.get("metadata", {}).get("tags", []):
            names = re.findall(r"^([A-Za-z_]\w*)\s*(?::[^=]*)?=(?!=)", cell.source, re.M)
            return [n for n in dict.fromkeys(names) if n not in declared]
    return []


def _parse_overrides(parameters: Mapping[str, Any] | None) -> tuple[dict, dict]:
    """Split ``{"name": v, "10_free:name": v}`` into global and per-notebook overrides."""
    glob, per = {}, {}
    for key, value in (parameters or {}).items():
        if ":" in key:
            nb, name = key.split(":", 1)
            per.setdefault(nb.removesuffix(".ipynb"), {})[name] = value
        else:
            glob[key] = value
    return glob, per


# ---------------------------------------------------------------------------- execution
def _execute_notebook(src: str, dst: str, params: dict, cwd: str, timeout: float | None,
                      log: str | None = None) -> dict:
    """Worker (runs in a spawned process): papermill one notebook, never raise.

    The kernel's and papermill's stderr go to ``log`` (kept in the report's
    ``logs/``) so the console shows only the progress lines.
    """
    os.environ.pop("MPLBACKEND", None)  # let the kernel use the inline backend
    os.environ.setdefault("PYTHONHASHSEED", "0")
    os.environ.setdefault("SOURCE_DATE_EPOCH", "0")  # no build date in SVG/PDF metadata
    # one BLAS thread per kernel: the notebooks already run in parallel, and
    # oversubscribed OpenBLAS threads make small eigenproblems ~100x slower
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")
    if log:
        fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
        os.dup2(fd, 2)
        os.close(fd)
        sys.stderr = open(2, "w", closefd=False, buffering=1)
    t0 = time.perf_counter()
    try:
        import papermill
        from papermill.exceptions import PapermillExecutionError
        km = _worker_kernel(cwd)  # this worker's kernel, reused (a fresh namespace per notebook)
        offset = _kernel_log_size(km)
        cpu0 = _kernel_cpu(km)
        try:
            # the executed notebook is written once at the end (and by papermill on a cell
            # error), not after every cell: papermill's per-cell save serialises and validates
            # the whole notebook, its figures included, twice per cell (~0.5 s CPU a notebook)
            papermill.execute_notebook(src, dst, parameters=params, cwd=cwd, kernel_name="python3",
                                       progress_bar=False, log_output=False,
                                       execution_timeout=timeout, km=km,
                                       request_save_on_cell_execute=False)
        finally:  # the kernel's stderr while this notebook ran, into the notebook's log
            text = _kernel_log_since(km, offset)
            if text:
                with contextlib.suppress(OSError):
                    os.write(2, text)
    except PapermillExecutionError as e:  # a cell raised
        src_lines = [ln for ln in (e.source or "").splitlines() if ln.strip()]
        return {"ok": False, "seconds": time.perf_counter() - t0, "cell_index": e.cell_index,
                "exec_count": e.exec_count, "ename": e.ename, "evalue": str(e.evalue).strip(),
                "source_line": src_lines[0][:80] if src_lines else ""}
    except BaseException as e:  # kernel died, timeout, bad notebook, ...
        return {"ok": False, "seconds": time.perf_counter() - t0, "cell_index": None,
                "exec_count": None, "ename": type(e).__name__,
                "evalue": " ".join(str(e).split())[:300], "source_line": ""}
    cpu1 = _kernel_cpu(km)
    return {"ok": True, "seconds": time.perf_counter() - t0,
            "cpu_seconds": None if cpu0 is None or cpu1 is None else cpu1 - cpu0}


def _own_cpu() -> float:
    """CPU time [s] of this process and of its children that have exited and been waited for."""
    import resource
    me, ch = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + ch.ru_utime + ch.ru_stime


def _kernel_cpu(km) -> float | None:
    """CPU time (user + system) [s] the kernel process has used so far, or ``None``.

    Read from ``/proc/<pid>/stat`` (Linux); the kernel's CPU time is what a notebook costs
    on a loaded machine, where its wall time mostly measures the other processes.
    """
    try:
        pid = km.provisioner.pid
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (AttributeError, OSError, ValueError, IndexError, TypeError):
        return None


#: Modules every report notebook imports: loaded once per worker kernel at warm-up.
KERNEL_PRELOAD = ("numpy", "pandas", "scipy.linalg", "matplotlib.pyplot", "torsionlab",
                  "torsionlab.reporting.nbtools", "torsionlab.reporting.study")
#: Run in the worker's kernel before each notebook: a fresh user namespace (IPython's
#: ``reset``: every name, the output history and the execution count; imported modules stay
#: loaded, which is what makes the reuse worthwhile), no open figures.
_KERNEL_RESET = ("get_ipython().reset(new_session=True)\n"
                 "import matplotlib.pyplot as __plt; __plt.close('all'); del __plt")
#: Run once in each worker kernel after the preload imports: the objects they created (modules,
#: functions, classes: ~10^6 of them) move to the permanent generation, so the cyclic garbage
#: collector no longer traverses them in every full collection while the notebooks run (nothing
#: else changes: objects are still freed by reference counting, later garbage is still collected).
_KERNEL_FREEZE = "import gc as __gc; __gc.collect(); __gc.freeze(); del __gc\n"
_KERNELS: dict = {}   # per worker process: cwd -> started kernel manager


def _kernel_run(km, code: str, timeout: float = 120.0) -> None:
    kc = km.client()
    kc.start_channels()
    try:
        kc.wait_for_ready(timeout=timeout)
        reply = kc.execute_interactive(code, timeout=timeout, store_history=False,
                                       output_hook=lambda _msg: None)
        if reply["content"].get("status") != "ok":
            raise RuntimeError(f"kernel set-up failed: {reply['content'].get('evalue', '')}")
    finally:
        kc.stop_channels()


def _worker_kernel(cwd: str):
    """This worker's kernel for notebooks run from ``cwd``: started once, reset before each use.

    Kernel start and the imports every notebook makes (:data:`KERNEL_PRELOAD`) cost about
    2 s per notebook; a worker keeps one kernel and gives each notebook a fresh namespace
    (:data:`_KERNEL_RESET`). The kernel dies with the worker (even on SIGKILL,
    :class:`~torsionlab.reporting.lifecycle.ReportKernelManager`) and is shut down cleanly
    when the worker exits. A dead kernel is replaced.
    """
    km = _KERNELS.get(cwd)
    if km is not None and km.is_alive():
        _kernel_run(km, _KERNEL_RESET)
        return km
    from multiprocessing import util

    from .lifecycle import ReportKernelManager
    # the kernel's own stderr (its log lines, C-level warnings) goes to a file of this worker;
    # each notebook's log receives the part written while it ran (_kernel_log_since)
    fd, log = tempfile.mkstemp(prefix="tl-kernel-", suffix=".log")
    km = ReportKernelManager(kernel_name="python3")
    with os.fdopen(fd, "ab", buffering=0) as fh:
        km.start_kernel(cwd=cwd, stderr=fh)
    km._tl_log = log
    _kernel_run(km, "import " + ", ".join(KERNEL_PRELOAD) + "\n" + _KERNEL_FREEZE + _KERNEL_RESET)
    _KERNELS[cwd] = km

    def _shutdown(km=km, log=log):
        with contextlib.suppress(Exception):
            km.shutdown_kernel(now=True)
        with contextlib.suppress(OSError):
            os.unlink(log)
    util.Finalize(km, _shutdown, exitpriority=10)
    return km


def _kernel_log_size(km) -> int:
    try:
        return os.path.getsize(km._tl_log)
    except (AttributeError, OSError):
        return 0


def _kernel_log_since(km, offset: int) -> bytes:
    """What the kernel wrote to its stderr file since ``offset``."""
    try:
        with open(km._tl_log, "rb") as f:
            f.seek(offset)
            return f.read()
    except (AttributeError, OSError):
        return b""


def _worker_init(parent_pid: int) -> None:
    """Pool worker start: die with the build (SIGKILL on its death); Ctrl-C is the build's."""
    import signal
    lifecycle.die_with_parent(signal.SIGKILL, parent_pid)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _worker_warm(cwd: str | None = None) -> int:
    """Import papermill/nbclient in a fresh worker and start its kernel (``cwd``: the notebooks'
    working directory) while the build prepares its jobs."""
    import nbformat.validator  # noqa: F401  (the schema grammar build: ~2 s cold)
    import papermill  # noqa: F401
    import nbclient  # noqa: F401
    if cwd is not None:
        os.environ.pop("MPLBACKEND", None)  # as _execute_notebook: the kernel's inline backend
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ.setdefault(var, "1")
        os.environ.setdefault("PYTHONHASHSEED", "0")
        os.environ.setdefault("SOURCE_DATE_EPOCH", "0")
        with contextlib.suppress(Exception):  # a failure here shows again when a notebook runs
            _worker_kernel(cwd)
    return os.getpid()


def is_paper_train(pt) -> bool:
    """Whether a model is a reconstruction of the paper's train: it declares the paper-only roles
    (``gearbox_shafts``, ``twist_points``: the elements and points of the paper's Fig. 10/11) that
    the paper's findings need. Prose about the paper's train (:data:`PAPER_TRAIN_TAG`) is
    in its report only then."""
    roles = getattr(pt, "roles", None) or {}
    return all(roles.get(k) for k in PAPER_ROLES)


def report_source(path: Path, dest_dir: Path, paper_train: bool = True) -> Path:
    """The notebook the report executes: ``path`` without its :data:`REPORT_SKIP_TAG` cells
    (and, for a model that is not the paper's train, without its :data:`PAPER_TRAIN_TAG` cells).

    Returns ``path`` itself when it has no such cell, else a copy written into ``dest_dir``.
    """
    import nbformat
    nb = nbformat.read(str(path), as_version=4)
    drop = {REPORT_SKIP_TAG} | (set() if paper_train else {PAPER_TRAIN_TAG})
    keep = [c for c in nb.cells if not drop & set(c.get("metadata", {}).get("tags", []))]
    if len(keep) == len(nb.cells):
        return path
    nb.cells = keep
    dest_dir.mkdir(parents=True, exist_ok=True)
    out = dest_dir / path.name
    nbformat.write(nb, str(out))
    return out


@dataclass
class _Job:
    path: Path
    params: dict
    part_dir: Path
    executed: Path
    declared: dict = field(default_factory=dict)
    result: dict | None = None
    source: Path | None = None  # what papermill runs (path without its report-skip cells)

    @property
    def stem(self) -> str:
        return self.path.stem


def _failure_message(job: _Job, failed_dir: Path | None) -> str:
    r = job.result or {}
    if r.get("cell_index") is not None:
        where = f"cell {r['cell_index']} (In [{r.get('exec_count')}]"
        where += f": {r['source_line']!r})" if r.get("source_line") else ")"
    else:
        where = "before or outside any cell"
    msg = f"notebook {job.path.name} failed in {where}: {r.get('ename')}: {r.get('evalue')}"
    if failed_dir is not None and (failed_dir / "notebooks" / job.path.name).exists():
        msg += f"; executed copy in {_rel(failed_dir / 'notebooks' / job.path.name)}"
    return msg + "; the last good report was left untouched"


# ------------------------------------------------------------------------------ HTML/PDF
#: Cell tags hidden from the report (nbval still runs and checks those cells).
REPORT_REMOVE_CELL_TAGS = ("remove-cell", "remove_cell", "report-hide")
REPORT_REMOVE_OUTPUT_TAGS = ("remove-output", "remove_output")


def _exporter():
    from nbconvert import HTMLExporter
    from nbconvert.preprocessors import TagRemovePreprocessor
    exp = HTMLExporter(template_name="lab")
    exp.exclude_input = True
    exp.exclude_input_prompt = True
    exp.exclude_output_prompt = True
    exp.mathjax_url = "about:blank"  # replaced by the inlined MathJax 3 (document.finish_html)
    exp.require_js_url = ""  # no CDN fetches: the reports are built offline
    exp.register_preprocessor(TagRemovePreprocessor(
        remove_cell_tags=set(REPORT_REMOVE_CELL_TAGS),
        remove_all_outputs_tags=set(REPORT_REMOVE_OUTPUT_TAGS)), enabled=True)
    return exp


def _postprocess_html(body: str, title: str) -> str:
    from .document import finish_html
    css = (TEMPLATES / "report.css").read_text()
    body = body.replace('<script src=""></script>', "").replace('<script src=""> </script>', "")
    body = finish_html(body, css)
    body = re.sub(r"<title>.*?</title>", lambda _m: f"<title>{_escape(title)}</title>", body,
                  count=1, flags=re.S)
    body = re.sub(r"<head[^>]*>", lambda m: m.group(0) + "\n" + _CSP_META, body, count=1)
    return body.replace("</head>", f"<style type=\"text/css\">\n{css}\n</style>\n</head>", 1)


def _escape(s) -> str:
    """HTML-escape any text (``& < > " '``): every model string goes through it."""
    import html
    return html.escape(str(s), quote=True)


#: Markdown/TeX characters written as entities in :func:`_md` (``|`` would split a table
#: cell, ``*``/``_`` start emphasis, a backtick a code span, ``$``/``\\`` TeX for MathJax).
_MD_ENTITIES = {"|": "&#124;", "*": "&#42;", "_": "&#95;", "`": "&#96;", "[": "&#91;",
                "]": "&#93;", "\\": "&#92;", "$": "&#36;", "#": "&#35;", "~": "&#126;"}


def _md(s) -> str:
    """A model string (name, gear id, path) as inert text inside a Markdown cell.

    HTML-escaped, Markdown specials as entities, one line, inside a
    ``tex2jax_ignore`` span so that MathJax does not typeset a ``$`` in it.
    """
    plain = " ".join(str(s).split())
    text = "".join(_MD_ENTITIES.get(c, c) for c in _escape(plain))
    if text == plain:  # nothing special (e.g. a gear id): plain text
        return text
    return f'<span class="tex2jax_ignore">{text}</span>'


#: Content-Security-Policy of every page: no fetch/XHR, frames, plugins, forms or <base>, so
#: a page (and Chromium printing it) cannot read or embed local files; scripts, styles and
#: images are left to the template (MathJax).
CSP = "connect-src 'none'; frame-src 'none'; object-src 'none'; form-action 'none'; base-uri 'none'"
_CSP_META = f'<meta http-equiv="Content-Security-Policy" content="{CSP}">'


#: The exporter of this process (:func:`_exporter`), made once: a new HTMLExporter compiles its
#: Jinja templates again (0.1 s CPU a notebook, half the cost of an export); the exporter keeps
#: no state between notebooks (the same HTML; ``tests/test_report_fastpaths.py``).
_EXPORTER = None


def export_html(nb, title: str) -> str:
    """HTML of a notebook node with code hidden, local MathJax and the A4 report CSS."""
    global _EXPORTER
    if _EXPORTER is None:
        _EXPORTER = _exporter()
    body, _ = _EXPORTER.from_notebook_node(nb)
    return _postprocess_html(body, title)


def find_chromium() -> str | None:
    """Path of a Chromium executable (``$TORSIONLAB_CHROMIUM`` first), or ``None``."""
    env = os.environ.get("TORSIONLAB_CHROMIUM")
    if env:
        return env
    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        p = shutil.which(name)
        if p:
            return p
    return None


#: Chromium's command line (headless, offline, no profile state). No --allow-file-access-from-files:
#: no page script reads local files.
_CHROMIUM_FLAGS = ("--headless", "--disable-gpu", "--disable-background-networking",
                   "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
                   "--disable-extensions", "--disable-default-apps", "--mute-audio",
                   "--run-all-compositor-stages-before-draw",
                   # no spare renderer kept warm beside the page's own (~1 s CPU of start-up)
                   "--disable-features=SpareRendererForSitePerProcess")
#: Virtual time [ms] given to the loaded page before it is printed (as ``--virtual-time-budget``:
#: timers fire at once, so this costs no wall time on a page that is idle after loading).
PDF_VIRTUAL_TIME_BUDGET_MS = 30000
#: ``Page.printToPDF`` with exactly the parameters of ``chromium --headless --print-to-pdf
#: --no-pdf-header-footer`` (components/headless/command_handler/headless_command.js): the
#: same PDF as the command line printed.
_PRINT_PARAMS = {"displayHeaderFooter": False, "generateTaggedPDF": True, "printBackground": True,
                 "preferCSSPageSize": True}


class Chromium:
    """A headless Chromium driven over the DevTools protocol on a pipe (``--remote-debugging-pipe``).

    Started ahead (:meth:`start`, e.g. while the last notebook still runs) and its page prepared
    (:meth:`prepare`), so that printing the report (:meth:`print_pdf`) pays neither the browser's
    start-up nor its exit. It prints exactly as ``chromium --headless --print-to-pdf
    --no-pdf-header-footer --virtual-time-budget=30000`` does: a fresh browser context, the page
    loaded to its ``load`` event, the virtual-time budget, then ``Page.printToPDF`` with the
    command line's parameters (:data:`_PRINT_PARAMS`).

    The browser runs in its own process group (killed as a whole by :meth:`close`), dies with
    this process, and has its own temporary profile.
    """

    def __init__(self, exe: str | None = None):
        self.exe = exe or find_chromium()
        if self.exe is None:
            raise ReportError("chromium not found (run `make setup`); needed for the PDF")
        self._profile = tempfile.mkdtemp(prefix="tl-chromium-")
        self._proc = None
        self._lock = None
        self._cond = None
        self._replies: dict[int, dict] = {}
        self._events: list[dict] = []
        self._next_id = 0
        self._eof = False
        self._session = None
        self._target = None

    # -- process and pipe
    def start(self) -> "Chromium":
        """Start the browser (returns at once; the protocol is read by a background thread)."""
        import threading
        if self._proc is not None:
            return self
        cmd = [self.exe, *_CHROMIUM_FLAGS, f"--user-data-dir={self._profile}",
               "--remote-debugging-pipe"]
        if hasattr(os, "geteuid") and os.geteuid() == 0:
            cmd.insert(1, "--no-sandbox")
        env = dict(os.environ, HOME=self._profile, XDG_CONFIG_HOME=self._profile,
                   XDG_CACHE_HOME=self._profile)
        to_chrome_r, self._w = os.pipe()      # commands: Chromium reads its fd 3
        self._r, from_chrome_w = os.pipe()    # replies and events: Chromium writes its fd 4
        die = lifecycle.preexec_die_with_parent()

        def preexec():  # the pipe ends onto fds 3 and 4 (via fds >= 10: they may be 3 or 4)
            import fcntl
            r, w = fcntl.fcntl(to_chrome_r, fcntl.F_DUPFD, 10), fcntl.fcntl(from_chrome_w, fcntl.F_DUPFD, 10)
            os.dup2(r, 3)
            os.dup2(w, 4)
            die()
        try:
            # close_fds=False keeps the fds 3 and 4 made in preexec (dup2: inheritable); every
            # other fd of this process is non-inheritable (PEP 446) and does not reach Chromium
            self._proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                          stderr=subprocess.PIPE, env=env, start_new_session=True,
                                          preexec_fn=preexec, close_fds=False)
        finally:
            os.close(to_chrome_r)
            os.close(from_chrome_w)
        self._lock = threading.Lock()
        self._cond = threading.Condition(self._lock)
        self._stderr: list[bytes] = []
        threading.Thread(target=self._read, daemon=True).start()
        threading.Thread(target=lambda: self._stderr.extend(self._proc.stderr), daemon=True).start()
        return self

    def _read(self) -> None:
        buf = b""
        while True:
            try:
                chunk = os.read(self._r, 1 << 20)
            except OSError:
                chunk = b""
            if not chunk:  # Chromium has gone: this thread owns the read end and closes it
                with contextlib.suppress(OSError):
                    os.close(self._r)
                with self._cond:
                    self._eof = True
                    self._cond.notify_all()
                return
            buf += chunk
            if b"\0" not in chunk:
                continue
            *msgs, buf = buf.split(b"\0")
            with self._cond:
                for raw in msgs:
                    m = json.loads(raw)
                    if "id" in m:
                        self._replies[m["id"]] = m
                    else:
                        self._events.append(m)
                self._cond.notify_all()

    def _send(self, method: str, params: dict | None = None, session: str | None = None) -> int:
        with self._lock:
            self._next_id += 1
            i = self._next_id
        msg = {"id": i, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        data = json.dumps(msg).encode() + b"\0"
        try:
            while data:
                data = data[os.write(self._w, data):]
        except OSError:  # EPIPE: the browser has exited
            raise ReportError(f"chromium exited while {method} was sent: {self._stderr_tail()}") from None
        return i

    def _stderr_tail(self) -> str:
        if self._proc is not None:
            with contextlib.suppress(Exception):
                self._proc.wait(timeout=2.0)
        return " ".join(b"".join(self._stderr).decode(errors="replace").strip().splitlines()[-2:])[:300]

    def _wait(self, pred: Callable[[], Any], deadline: float, what: str):
        with self._cond:
            while True:
                got = pred()
                if got is not None:
                    return got
                if self._eof:
                    raise ReportError(f"chromium exited while {what}: {self._stderr_tail()}")
                left = deadline - time.monotonic()
                if left <= 0:
                    raise TimeoutError(what)
                self._cond.wait(min(left, 1.0))

    def _reply(self, i: int, deadline: float, what: str) -> dict:
        m = self._wait(lambda: self._replies.pop(i, None), deadline, what)
        if "error" in m:
            raise ReportError(f"chromium: {what} failed: {m['error'].get('message', m['error'])}")
        return m.get("result", {})

    def _call(self, method: str, params: dict | None = None, session: str | None = None,
              deadline: float | None = None) -> dict:
        deadline = time.monotonic() + 60.0 if deadline is None else deadline
        return self._reply(self._send(method, params, session), deadline, method)

    def _event(self, pred: Callable[[dict], bool], deadline: float, what: str) -> dict:
        def find():
            for k, m in enumerate(self._events):
                if pred(m):
                    return self._events.pop(k)
            return None
        return self._wait(find, deadline, what)

    # -- printing
    def prepare(self, timeout: float = 60.0) -> "Chromium":
        """Start the browser if needed and open the page that will print (a fresh browser context
        with one ``about:blank`` target, as the command line's ``--print-to-pdf`` does)."""
        self.start()
        if self._session is None:
            deadline = time.monotonic() + timeout
            ctx = self._call("Target.createBrowserContext", deadline=deadline)["browserContextId"]
            self._target = self._call("Target.createTarget", {"url": "about:blank",
                                                              "browserContextId": ctx},
                                      deadline=deadline)["targetId"]
            self._session = self._call("Target.attachToTarget", {"targetId": self._target,
                                                                 "flatten": True},
                                       deadline=deadline)["sessionId"]
            self._call("Page.enable", session=self._session, deadline=deadline)
            self._call("Page.setLifecycleEventsEnabled", {"enabled": True}, session=self._session,
                       deadline=deadline)
        return self

    def print_pdf(self, html: Path, pdf: Path, timeout: float = 120.0,
                  during: Callable[[], None] | None = None) -> None:
        """Load ``html`` in the prepared page and print it to ``pdf`` (see :func:`print_pdf`)."""
        import base64
        t0 = time.monotonic()
        deadline = t0 + timeout
        try:
            self.prepare(timeout)
            sid = self._session
            nav = self._call("Page.navigate", {"url": Path(html).resolve().as_uri()}, session=sid,
                             deadline=deadline)
            if nav.get("errorText"):
                raise ReportError(f"chromium cannot load the page: {nav['errorText']}",
                                  source=str(html))
            loader = nav.get("loaderId")
            if during is not None:
                during()
            self._event(lambda m: m.get("method") == "Page.lifecycleEvent"
                        and m["params"].get("name") == "load"
                        and m["params"].get("loaderId") == loader, deadline, "loading the page")
            self._call("Emulation.setVirtualTimePolicy",
                       {"budget": PDF_VIRTUAL_TIME_BUDGET_MS, "maxVirtualTimeTaskStarvationCount": 9999,
                        "policy": "pauseIfNetworkFetchesPending"}, session=sid, deadline=deadline)
            self._event(lambda m: m.get("method") == "Emulation.virtualTimeBudgetExpired"
                        and m.get("sessionId") == sid, deadline, "running the page")
            data = base64.b64decode(self._call("Page.printToPDF", dict(_PRINT_PARAMS), session=sid,
                                               deadline=deadline)["data"])
        except TimeoutError:
            self.close()
            raise ReportError(f"chromium did not finish printing within {timeout:.0f} s",
                              source=str(html)) from None
        except BaseException:
            self.close()
            raise
        if not data:
            raise ReportError("chromium failed to print the PDF (empty output)", source=str(html))
        Path(pdf).write_bytes(data)

    #: CPU time [s] of the browser's helper processes (renderers, GPU, network, zygotes), read
    #: from ``/proc`` just before :meth:`close` killed them: killed with the browser, they are
    #: not reaped by this process, so ``RUSAGE_CHILDREN`` holds the browser process only.
    helper_cpu_seconds = 0.0

    def _helper_cpu(self) -> float:
        total, tck = 0, os.sysconf("SC_CLK_TCK")
        for name in os.listdir("/proc"):
            if not name.isdigit() or int(name) == self._proc.pid:
                continue
            try:
                with open(f"/proc/{name}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[2]) == self._proc.pid:   # process group: the browser's session
                total += int(fields[11]) + int(fields[12])
        return total / tck

    def close(self) -> None:
        """Stop the browser (its whole process group) and remove its profile."""
        if self._proc is not None:
            with contextlib.suppress(OSError):
                os.close(self._w)
            with contextlib.suppress(Exception):
                self.helper_cpu_seconds += self._helper_cpu()
            lifecycle.kill_process_group(self._proc)   # the reader thread sees EOF, closes its end
            self._proc = None
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def print_pdf(html: Path, pdf: Path, timeout: float = 120.0,
              during: Callable[[], None] | None = None, browser: Chromium | None = None) -> None:
    """Print ``html`` to ``pdf`` with headless Chromium, offline, A4 (from the page CSS).

    ``during``: called in this process while Chromium prints (an exception in it stops
    Chromium and propagates). ``browser``: a :class:`Chromium` started ahead (it is closed
    afterwards); default: one started here.

    Raises
    ------
    ReportError
        If Chromium is missing, fails or writes no PDF.
    """
    browser = browser if browser is not None else Chromium()
    with browser:
        browser.print_pdf(html, pdf, timeout=timeout, during=during)


def _md_cell(text: str, tags=()):
    import nbformat
    c = nbformat.v4.new_markdown_cell(text)
    if tags:
        c.metadata["tags"] = list(tags)
    return c


def _notebook_title(nb, fallback: str) -> str:
    for c in nb.cells:
        if c.cell_type == "markdown":
            for line in c.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return fallback


def _combined_notebook(executed: list[tuple[str, Any]], info: dict, figures: list[dict],
                       tables: list[dict]):
    """One notebook: cover with document control, every executed notebook, appendices."""
    import nbformat

    from .document import appendix_cells, cover_cells
    cells = cover_cells(info, info["study"], info.get("summary_included", False))
    for stem, nb in executed:
        cells.append(_md_cell(f"<a id=\"nb-{_escape(stem)}\"></a>", tags=("tl-newpage",)))
        for c in nb.cells:
            tags = c.get("metadata", {}).get("tags", [])
            if "injected-parameters" in tags or "parameters" in tags:
                continue
            cells.append(c)
    cells += appendix_cells(info["model_path"], info["study"].get("engine_file"), info["study"],
                            info.get("powertrain"))
    out = nbformat.v4.new_notebook(cells=cells)
    out.metadata["kernelspec"] = executed[0][1].metadata.get("kernelspec", {}) if executed else {}
    out.metadata["language_info"] = executed[0][1].metadata.get("language_info", {}) if executed else {}
    return out


def _index_page(info: dict, manifest: dict) -> str:
    gear_text = f"gear {_escape(info['gear'])}" if info["gear"] else "no gear table"
    li = "\n".join(
        f"<tr><td>{_escape(n['title'])}</td><td><a href=\"html/{_escape(n['stem'])}.html\">HTML</a></td>"
        f"<td><a href=\"notebooks/{_escape(n['stem'])}.ipynb\">ipynb</a></td><td>{n['seconds']:.1f} s</td>"
        f"<td>{len(n['figures'])} figures, {len(n['tables'])} tables</td></tr>"
        for n in manifest["notebooks"])
    figs = "\n".join(f"<li><a href=\"{_escape(f['png'])}\">{_escape(f['name'])}</a> "
                     f"(<a href=\"{_escape(f['svg'])}\">SVG</a>)</li>" for f in manifest["figures"])
    tabs = "\n".join(f"<li><a href=\"{_escape(t['csv'])}\">{_escape(t['name'])}</a></li>"
                     for t in manifest["tables"])
    css = (TEMPLATES / "report.css").read_text()
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
{_CSP_META}
<title>torsionlab report — {_escape(info['model_name'])}, {gear_text}</title>
<style>body{{font-family:"DejaVu Sans",sans-serif;max-width:900px;margin:2em auto;}}
{css}</style></head>
<body class="tl-index">
<h1>torsionlab report — {_escape(info['model_name'])}, {gear_text}</h1>
<p>Model <code>{_escape(info['model_rel'])}</code>; git commit <code>{_escape(info['git_commit'] or 'unknown')}</code>;
built in {manifest['timings']['total_s']:.1f} s.</p>
<p><b><a href="report.html">Combined report (HTML)</a></b> · <b><a href="report.pdf">PDF</a></b> ·
<a href="manifest.json">manifest.json</a></p>
<h2>Notebooks</h2>
<table><tr><th>Notebook</th><th></th><th></th><th>Run time</th><th>Outputs</th></tr>
{li}
</table>
<h2>Figures</h2><ul>{figs}</ul>
<h2>Tables</h2><ul>{tabs}</ul>
</body></html>
"""


# ------------------------------------------------------------------------------ build
def build_report(gear, model: str | os.PathLike = "data/paper_powertrain.yaml",
                 out_dir: str | os.PathLike | None = None, *,
                 notebooks_dir: str | os.PathLike | None = None,
                 parameters: Mapping[str, Any] | None = None, workers: int = 2,
                 pdf: bool = True, timeout: float | None = 600.0,
                 progress: Callable[[str], None] | None = print,
                 tolerance_study: str | os.PathLike | None = None) -> dict:
    """Run every report notebook for one gear and write the report folder.

    Parameters
    ----------
    gear : str or None
        Gear id (``"6"``, ``"R"``); ``None`` for a model without a gear table.
    model : path
        Model file, relative to the repository root or absolute.
    out_dir : path, optional
        Target folder (default ``<repo>/reports/gear<g>``). It is replaced only
        when the whole build succeeds.
    notebooks_dir : path, optional
        Folder with the notebooks (default ``<repo>/notebooks``); the notebooks
        run with it as working directory.
    parameters : mapping, optional
        Extra notebook parameters. ``"name": value`` goes to every notebook
        that declares ``name``; ``"<stem>:name": value`` only to notebook
        ``<stem>.ipynb``. A name no notebook declares is an error.
    workers : int
        Notebooks executed in parallel (each in its own kernel).
    pdf : bool
        Print ``report.pdf`` with headless Chromium.
    timeout : float, optional
        Per-cell execution timeout [s].
    progress : callable, optional
        Called with one line per event (``None``: silent).
    tolerance_study : path, optional
        A study file (``data/studies/*.yaml``, :func:`torsionlab.studies.spec.load_study`):
        adds the :data:`STUDY_NOTEBOOKS` (the tolerance section, contract 3) with
        ``study_path`` set to it. Validated before any kernel starts. ``None``: the report
        has no tolerance section.

    Returns
    -------
    dict
        The manifest (also written to ``manifest.json``).

    Raises
    ------
    ReportError, torsionlab.errors.TorsionlabError
        Bad gear/model/parameters (before any kernel starts), a failing
        notebook (:class:`NotebookFailed`, naming notebook and cell), or a
        failing HTML/PDF step. The target folder is never touched then.
    """
    say = progress or (lambda _line: None)
    t_start = time.perf_counter()
    # 1. validate everything cheap before any kernel starts
    pt, gear_id = check_gear(model, gear)
    model_path = _resolve_model(model)
    nb_dir = Path(notebooks_dir).resolve() if notebooks_dir else repo_root() / "notebooks"
    study_file = _resolve_study_file(tolerance_study) if tolerance_study not in (None, "") else None
    notebooks = discover_notebooks(nb_dir, with_study=study_file is not None)
    if study_file is not None and not any(p.name in STUDY_NOTEBOOKS for p in notebooks):
        raise ReportError(f"a study file was given but the notebooks folder has no "
                          f"{' or '.join(STUDY_NOTEBOOKS)} to report it", source=str(nb_dir))
    target = Path(out_dir).resolve() if out_dir else repo_root() / "reports" / (
        f"gear{gear_id}" if gear_id else "nogear")
    if pdf and find_chromium() is None:
        raise ReportError("chromium not found (run `make setup`); needed for the PDF "
                          "(or build without it: --no-pdf)")
    glob_over, per_over = _parse_overrides(parameters)
    # the one study configuration of this report (document structure, H11): study.<key>=value
    # overrides reach every notebook through the single injected `study` mapping
    from .study import resolve_study
    study_over = {k[len("study."):]: glob_over.pop(k) for k in list(glob_over) if k.startswith("study.")}
    if isinstance(glob_over.get("study"), Mapping):
        study_over = {**glob_over.pop("study"), **study_over}
    study = resolve_study(model_path, study_over)
    unknown_nb = set(per_over) - {p.stem for p in notebooks}
    if unknown_nb:
        raise ReportError("parameter override for a notebook that is not in the report",
                          field="parameters", value=sorted(unknown_nb))

    # lifecycle: SIGTERM/SIGHUP raise BuildInterrupted (cleanup below runs), one build per
    # target at a time (flock), leftovers of interrupted builds removed under the lock
    guard = contextlib.ExitStack()
    try:
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            guard.enter_context(lifecycle.interrupt_signals())
            guard.enter_context(lifecycle.TargetLock(target, say=say))
            lifecycle.clean_stale(target)
            tmp = Path(tempfile.mkdtemp(prefix=f"{lifecycle.work_prefix(target)}{os.getpid()}-",
                                        dir=target.parent))
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o777 & ~umask)  # mkdtemp's 0700 would become the report's mode
        except OSError as e:
            raise ReportError(f"cannot write the report folder: {e.strerror or e}",
                              source=str(e.filename or target.parent)) from None
    except BaseException:
        guard.close()
        raise
    pool = None
    browser: Chromium | None | bool = None   # the PDF's browser, started while the last notebook runs
    try:
        pool = _start_pool(workers, len(notebooks), nb_dir)
        jobs = []
        used = set()
        for p in notebooks:
            declared = notebook_parameters(p)
            lost = unparsed_parameters(p, declared)
            if lost:
                msg = (f"notebook {p.name}: papermill cannot parse the parameters-cell line(s) of "
                       f"{', '.join(lost)} (is there a '=' in a comment?)")
                if set(lost) & (set(PIPELINE_PARAMETERS) | set(glob_over) | set(per_over.get(p.stem, {}))):
                    raise ReportError(msg + "; they would not be injected")
                say(f"  warning: {msg}")
            part = tmp / "parts" / p.stem
            auto = {"gear": gear_id if gear_id is not None else "", "model_file": str(model_path),
                    "output_dir": str(part), "model_path": str(model_path), "out_dir": str(part)}
            auto["study"] = study
            if study_file is not None:
                auto["study_path"] = str(study_file)
            params = {k: v for k, v in auto.items() if k in declared}
            for k, v in {**glob_over, **per_over.get(p.stem, {})}.items():
                if k in declared:
                    params[k] = v
                    used.add(k)
                elif k in per_over.get(p.stem, {}):
                    raise ReportError(f"notebook {p.name} declares no parameter {k!r}",
                                      field="parameters", value=k)
            jobs.append(_Job(p, params, part, tmp / "notebooks" / p.name, declared,
                             source=report_source(p, tmp / "parts" / "_sources",
                                                 paper_train=is_paper_train(pt))))
        unused = set(glob_over) - used
        if unused:
            raise ReportError("no notebook declares these parameters", field="parameters",
                              value=sorted(unused))
        (tmp / "notebooks").mkdir(parents=True)

        # 2. run the notebooks
        say(f"report {target.name}: model {_rel(model_path)}, "
            f"{'gear ' + gear_id if gear_id else 'no gear table'}, {len(jobs)} notebooks, "
            f"{max(1, workers)} workers")
        import nbformat
        (tmp / "html").mkdir()
        exported: dict[str, tuple[Any, str]] = {}

        def read_one(job: _Job) -> None:  # each executed notebook as soon as it has run
            nb = nbformat.read(job.executed, as_version=4)
            exported[job.stem] = (nb, _notebook_title(nb, job.stem))

        def export_parts() -> None:
            # each notebook's own HTML: written while Chromium prints the PDF (the build
            # process only waits then, and the printing leaves a core free), not while the
            # notebooks run (both cores busy with the kernels)
            for job in jobs:
                nb, title = exported[job.stem]
                (tmp / "html" / f"{job.stem}.html").write_text(export_html(nb, title),
                                                                encoding="utf-8")

        def on_done(job: _Job) -> None:
            read_one(job)
            nonlocal browser
            # the PDF's browser started (and its page opened) as soon as a core is free: while the
            # last notebook runs, so that its start-up (~1 s) is not on the build's tail
            if pdf and browser is None and len(jobs) - len(exported) < max(1, workers):
                browser = Chromium()
                try:
                    browser.prepare()
                except Exception:  # pragma: no cover - print_pdf starts one again and reports
                    browser.close()
                    browser = False

        _run_jobs(jobs, nb_dir, workers, timeout, say, tmp, target, pool, on_done=on_done)
        pool = _stop_pool(pool)
        t_nb = time.perf_counter()

        # 3. collect figures and tables, write the combined HTML, PDF, manifest
        figures, tables, per_nb = _collect_outputs(jobs, tmp)
        executed, toc = [], []
        for job in jobs:
            if job.stem not in exported:  # pragma: no cover - every finished job was read
                read_one(job)
            nb, title = exported[job.stem]
            executed.append((job.stem, nb))
            toc.append((job.stem, title, job.result["seconds"]))
        commit = _git("rev-parse", "HEAD")
        dirty = bool(_git("status", "--porcelain", "--untracked-files=no"))
        from .document import SUMMARY_NOTEBOOK, model_revision
        info = {"gear": gear_id, "model_name": pt.name, "model_rel": _rel(model_path),
                "valid_gears": pt.gear_ids, "git_commit": commit, "git_dirty": dirty,
                "version": _versions()["torsionlab"], "toc": toc,
                "parameters": {j.stem: j.params for j in jobs}, "study": study,
                "model_path": model_path, "powertrain": pt,
                "model_revision": model_revision(model_path),
                "summary_included": any(j.path.name == SUMMARY_NOTEBOOK for j in jobs)}
        combined = _combined_notebook(executed, info, figures, tables)
        title = f"torsionlab report — {pt.name}, " + (f"gear {gear_id}" if gear_id else "no gear")
        (tmp / "report.html").write_text(export_html(combined, title), encoding="utf-8")
        t_html = time.perf_counter()
        say(f"  {target.name} html  report.html  {t_html - t_nb:5.1f} s")
        if pdf:
            ready, browser = browser or Chromium(), None
            print_pdf(tmp / "report.html", tmp / "report.pdf", during=export_parts, browser=ready)
            browser_cpu = ready.helper_cpu_seconds
            say(f"  {target.name} pdf   report.pdf (and the {len(jobs)} notebooks' HTML meanwhile)  "
                f"{time.perf_counter() - t_html:5.1f} s")
        else:
            export_parts()
        t_pdf = time.perf_counter()
        if not pdf:
            browser_cpu = 0.0

        manifest = {
            "report": target.name,
            "created_utc": _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat(),
            "model": {"path": _rel(model_path), "name": pt.name, "sha256": _sha256(model_path),
                      "gears": pt.gear_ids},
            "gear": gear_id,
            "study": _jsonable(study),
            "tolerance_study": ({"path": _rel(study_file), "sha256": _sha256(study_file)}
                                if study_file is not None else None),
            "git": {"commit": commit, "dirty": dirty},
            "versions": _versions(),
            "platform": {"python": sys.version.split()[0], "system": platform.platform()},
            "inputs": _inputs(jobs, model_path),
            "notebooks": [{"stem": j.stem, "file": j.path.name, "source": _rel(j.path),
                           "source_sha256": _sha256(j.path), "title": t,
                           # output_dir was a per-notebook build folder, merged into figures/
                           # and tables/ and deleted: recorded as the report folder itself
                           "parameters": _jsonable({k: ("." if k in ("output_dir", "out_dir") else v)
                                                    for k, v in j.params.items()}),
                           "declared_parameters": sorted(j.declared),
                           "seconds": round(j.result["seconds"], 2),
                           "cpu_seconds": (round(j.result["cpu_seconds"], 2)
                                           if j.result.get("cpu_seconds") is not None else None),
                           "figures": per_nb[j.stem]["figures"],
                           "tables": per_nb[j.stem]["tables"]}
                          for j, (_, t, _) in zip(jobs, toc)],
            "figures": figures,
            "tables": tables,
            "outputs": {"index": "index.html", "combined_html": "report.html",
                        "pdf": "report.pdf" if pdf else None,
                        "html": [f"html/{j.stem}.html" for j in jobs],
                        "executed": [f"notebooks/{j.path.name}" for j in jobs]},
            "timings": {"notebooks_s": round(t_nb - t_start, 2), "html_s": round(t_html - t_nb, 2),
                        "pdf_s": round(t_pdf - t_html, 2),
                        # CPU: the kernels while they ran the notebooks; this process (HTML,
                        # manifest) with its children that have exited (Chromium; the workers
                        # and their kernels, stopped before the HTML step), and Chromium's
                        # helper processes (Chromium.helper_cpu_seconds)
                        "notebooks_cpu_s": round(sum(j.result.get("cpu_seconds") or 0.0
                                                     for j in jobs), 2),
                        "total_cpu_s": round(_own_cpu() + browser_cpu, 2)},
        }
        manifest["timings"]["total_s"] = round(time.perf_counter() - t_start, 2)
        (tmp / "index.html").write_text(_index_page(info, manifest), encoding="utf-8")
        (tmp / "manifest.json").write_text(json.dumps(manifest, indent=2, sort_keys=False) + "\n")
        shutil.rmtree(tmp / "parts", ignore_errors=True)
        _swap_into_place(tmp, target)
    except NotebookFailed:
        raise
    except BaseException:
        pool = _stop_pool(pool, kill=True)
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    finally:
        _stop_pool(pool, kill=True)
        if browser:
            browser.close()
        guard.close()
    say(f"report {target.name}: done in {time.perf_counter() - t_start:.1f} s (CPU "
        f"{manifest['timings']['total_cpu_s']:.1f} s) → {_rel(target)}")
    return manifest


def _start_pool(workers: int, n_jobs: int, cwd: str | os.PathLike | None = None):
    """The notebook workers, started once per build and warmed up (papermill imported) at once.

    Each worker dies with the build (PR_SET_PDEATHSIG) and its kernels with it
    (:class:`~torsionlab.reporting.lifecycle.ReportKernelManager`).
    """
    n = max(1, min(workers, n_jobs))
    pool = cf.ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"),
                                  initializer=_worker_init, initargs=(os.getpid(),))
    for _ in range(n):
        pool.submit(_worker_warm, None if cwd is None else str(cwd))
    return pool


def _stop_pool(pool, kill: bool = False):
    """Shut the pool down; ``kill``: SIGKILL its workers first (their kernels die with them).

    Waits at most a few seconds for the workers to be gone; returns ``None``.
    """
    if pool is None:
        return None
    procs = list((getattr(pool, "_processes", None) or {}).values())
    if kill:
        for p in procs:
            with contextlib.suppress(Exception):
                p.kill()
    pool.shutdown(wait=not kill, cancel_futures=True)
    if kill:
        lifecycle.wait_gone([p.pid for p in procs if p.pid], timeout=5.0)
        for p in procs:
            with contextlib.suppress(Exception):
                p.join(timeout=0.1)
    return None


def _run_jobs(jobs: list[_Job], nb_dir: Path, workers: int, timeout, say, tmp: Path,
              target: Path, pool=None, on_done: Callable[[_Job], None] | None = None) -> None:
    """Execute the jobs (in parallel); on the first failure stop and raise NotebookFailed.

    ``pool``: the build's worker pool (:func:`_start_pool`); one is started when
    ``None``. On the first failure the workers are killed (the other notebooks
    are not needed any more). ``on_done(job)`` is called in this process for every job
    that succeeded, as soon as it has (while the other jobs run).
    """
    n = len(jobs)
    width = max(len(j.path.name) for j in jobs)
    # longest first (times of the last good report; new notebooks first): shortest total time
    # (no report at the target yet, e.g. a fresh clone or a test's temporary folder: the times of
    # another report of the same reports folder or of the repository's, else the highest-numbered
    # notebooks first -- the assessment and the identification are the long ones)
    last = {}
    for mf in [target / "manifest.json", *sorted(target.parent.glob("*/manifest.json")),
               *sorted((repo_root() / "reports").glob("*/manifest.json"))]:
        try:
            last = {nb["stem"]: float(nb["seconds"]) for nb in json.loads(mf.read_text())["notebooks"]}
        except (OSError, ValueError, KeyError, TypeError):
            continue
        if last:
            break
    rank = {j.stem: i for i, j in enumerate(jobs)}
    order = sorted(jobs, key=lambda j: (-last.get(j.stem, float("inf")), -rank[j.stem]))
    own = pool is None
    if own:
        pool = _start_pool(workers, n)
    failed: _Job | None = None
    done = 0
    try:
        (tmp / "logs").mkdir(exist_ok=True)
        futs = {pool.submit(_execute_notebook, str(j.source or j.path), str(j.executed), j.params,
                            str(nb_dir), timeout, str(tmp / "logs" / f"{j.stem}.log")): j
                for j in order}
        for fut in cf.as_completed(futs):
            job = futs[fut]
            try:
                job.result = fut.result()
            except BaseException as e:  # the worker process itself died
                job.result = {"ok": False, "seconds": 0.0, "cell_index": None, "exec_count": None,
                              "ename": type(e).__name__, "evalue": str(e), "source_line": ""}
            done += 1
            status = "ok" if job.result["ok"] else "FAILED"
            cpu = job.result.get("cpu_seconds")
            say(f"  {target.name} [{done}/{n}] {job.path.name:<{width}}  {status:<6} "
                f"{job.result['seconds']:5.1f} s" + (f", CPU {cpu:5.1f} s" if cpu is not None else ""))
            if not job.result["ok"] and failed is None:
                failed = job
                break
            if on_done is not None:
                on_done(job)
    except BaseException:
        _stop_pool(pool, kill=True)
        raise
    if failed is not None:
        _stop_pool(pool, kill=True)
    elif own:
        _stop_pool(pool)
    if failed is not None:
        failed_dir = target.parent / f"{target.name}.failed"
        shutil.rmtree(failed_dir, ignore_errors=True)
        shutil.rmtree(tmp / "parts", ignore_errors=True)
        tmp.rename(failed_dir)
        raise NotebookFailed(_failure_message(failed, failed_dir), notebook=failed.path.name,
                             failed_dir=failed_dir, details=failed.result)


def _collect_outputs(jobs: list[_Job], tmp: Path):
    """Merge every notebook's figures/tables into the report's ``figures/``, ``tables/``."""
    (tmp / "figures").mkdir()
    (tmp / "tables").mkdir()
    figures, tables, per_nb = [], [], {}
    seen_fig, seen_tab = set(), set()
    for job in jobs:
        per_nb[job.stem] = {"figures": [], "tables": []}
        fig_dir, tab_dir = job.part_dir / "figures", job.part_dir / "tables"
        names = sorted({p.stem for p in fig_dir.glob("*.png")} | {p.stem for p in fig_dir.glob("*.svg")}) \
            if fig_dir.is_dir() else []
        for name in names:
            final = name if name not in seen_fig else f"{job.stem}__{name}"
            seen_fig.add(final)
            entry = {"name": final, "notebook": job.stem, "paper_figure": paper_figure_number(name)}
            for ext in ("png", "svg"):
                src = fig_dir / f"{name}.{ext}"
                if src.exists():
                    shutil.move(str(src), tmp / "figures" / f"{final}.{ext}")
                    entry[ext] = f"figures/{final}.{ext}"
                else:
                    entry[ext] = None
            figures.append(entry)
            per_nb[job.stem]["figures"].append(final)
        for src in sorted(tab_dir.glob("*.csv")) if tab_dir.is_dir() else []:
            final = src.stem if src.stem not in seen_tab else f"{job.stem}__{src.stem}"
            seen_tab.add(final)
            dst = tmp / "tables" / f"{final}.csv"
            shutil.move(str(src), dst)
            tables.append({"name": final, "notebook": job.stem, "csv": f"tables/{final}.csv",
                           "sha256": _sha256(dst)})
            per_nb[job.stem]["tables"].append(final)
    return figures, tables, per_nb


def _inputs(jobs: list[_Job], model_path: Path) -> list[dict]:
    """Every input file: the model and every parameter value that names an existing file."""
    files = {model_path.resolve()}
    for j in jobs:
        for k, v in {**j.declared, **j.params}.items():
            if k in ("output_dir", "out_dir") or not isinstance(v, str) or not v or len(v) > 500:
                continue
            for cand in (Path(v), repo_root() / v):
                try:
                    if cand.is_file():
                        files.add(cand.resolve())
                        break
                except OSError:
                    pass
    files |= {j.path.resolve() for j in jobs}
    return [{"path": _rel(p), "sha256": _sha256(p)} for p in sorted(files)]


def _swap_into_place(tmp: Path, target: Path) -> None:
    """Replace ``target`` by ``tmp`` atomically (:func:`lifecycle.swap_into_place`; under the lock)."""
    lifecycle.swap_into_place(tmp, target)
    shutil.rmtree(target.parent / f"{target.name}.failed", ignore_errors=True)


# ------------------------------------------------------------------------- paper figures
def paper_figure_number(name: str) -> int | None:
    """The paper's figure number of a figure name (``fig09_...`` or :data:`PAPER_FIGURES`)."""
    m = _FIG_NUMBER.match(name)
    if m:
        return int(m.group(1))
    for pattern, number in PAPER_FIGURES.items():
        if re.search(pattern, name, re.IGNORECASE):
            return number
    return None


def collect_paper_figures(report_dirs: Iterable[str | os.PathLike],
                          out_dir: str | os.PathLike | None = None,
                          progress: Callable[[str], None] | None = print) -> list[dict]:
    """Collect every figure of several gear reports into one folder with paper numbers.

    A figure that maps to a paper figure is named ``figNN_<name>``; others
    ``extra_<name>``. A figure identical (same PNG bytes) in every report is
    kept once; otherwise each gear's copy gets a ``_gear<g>`` suffix.

    Returns
    -------
    list of dict
        One entry per file written (also in ``<out_dir>/figures.json``).
    """
    say = progress or (lambda _line: None)
    out = Path(out_dir) if out_dir else repo_root() / "reports" / "paper"
    reports = [Path(r) for r in report_dirs]
    by_name: dict[str, list[tuple[str, Path, dict]]] = {}
    for r in reports:
        mf = r / "manifest.json"
        if not mf.exists():
            raise ReportError("not a report folder (no manifest.json); run `make report` first",
                              source=str(r))
        man = json.loads(mf.read_text())
        label = man.get("gear") or r.name
        for f in man["figures"]:
            by_name.setdefault(f["name"], []).append((label, r, f))
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.building-", dir=out.parent if out.parent.exists()
                                else None))
    written = []
    try:
        for name, items in sorted(by_name.items()):
            num = items[0][2].get("paper_figure") or paper_figure_number(name)
            base = (name if _FIG_NUMBER.match(name) else f"fig{num:02d}_{name}") if num else f"extra_{name}"
            hashes = {_sha256(r / f["png"]) for _, r, f in items if f.get("png")}
            same = len(items) == len(reports) and len(hashes) == 1
            for label, r, f in (items[:1] if same else items):
                stem = base if same or f"gear{label}" in name.lower() else f"{base}_gear{label}"
                for ext in ("png", "svg"):
                    if f.get(ext):
                        shutil.copy2(r / f[ext], tmp / f"{stem}.{ext}")
                written.append({"file": stem, "paper_figure": num, "source": f"{r.name}/{f.get('png')}",
                                "gears": [i[0] for i in items] if same else [label]})
        (tmp / "figures.json").write_text(json.dumps(written, indent=2) + "\n")
        out.parent.mkdir(parents=True, exist_ok=True)
        with lifecycle.TargetLock(out):
            _swap_into_place(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    n_paper = len({w["paper_figure"] for w in written if w["paper_figure"]})
    say(f"figures: {len(written)} figures ({n_paper} paper figure numbers) → {_rel(out)}")
    return written
