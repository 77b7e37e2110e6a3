"""The report's tail (figures' legends, the PDF print, the worker kernels) gives what it gave.

* a ``loc="best"`` legend fixed after the PNG's draw at the code its search chose
  (:func:`nbtools._watch_best_legends`): the PNG and the SVG are the same bytes as with the
  search at every draw;
* the PDF printed by a :class:`~torsionlab.reporting.pipeline.Chromium` started ahead (DevTools
  protocol on a pipe) against ``chromium --headless --print-to-pdf`` (the previous path): the same
  pages, text, images and rendered pixels;
* each worker kernel freezes the preloaded objects out of the cyclic collector.
"""
import io
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest


def _legend_figure():
    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(7, 5), layout="constrained")
    x = np.linspace(0, 10, 3000)
    for k, ax in enumerate(axes.flat):
        # data filling different corners, so that "best" picks different codes
        ax.plot(x, np.sin(x + k) + (k - 1.5) * x / 4, label="a")
        ax.plot(x, np.cos(x * (k + 1)), ".", ms=1, label="b")
        ax.set(xlabel="speed [r/min]", ylabel="stress [MPa]")
        ax.legend(fontsize=8)
    axes[1, 1].legend(loc="upper left")   # a fixed code stays as it is
    return fig


def test_fixed_best_legends_give_the_same_png_and_svg(monkeypatch):
    import matplotlib.pyplot as plt
    from matplotlib.legend import Legend
    from torsionlab.reporting import nbtools

    def render(fig):
        png, bbox = nbtools._render_png(fig, 150)
        svg = io.BytesIO()
        nbtools._save_format(fig, svg, "svg", "x", bbox)
        return png, svg.getvalue()

    new_fig = _legend_figure()
    new = render(new_fig)
    codes = [leg._loc for leg in new_fig.findobj(Legend)]
    with monkeypatch.context() as m:  # the previous path: "best" searched at every draw
        m.setattr(nbtools, "_watch_best_legends", lambda fig: [])
        old_fig = _legend_figure()
        old = render(old_fig)
        assert [leg._loc for leg in old_fig.findobj(Legend)] == [0, 0, 0, 2]
    assert 0 not in codes and codes[-1] == 2 and len(set(codes[:3])) > 1
    assert new[0] == old[0]     # PNG: the same bytes
    assert new[1] == old[1]     # SVG: the same bytes
    assert all("_find_best_position" not in leg.__dict__ for leg in new_fig.findobj(Legend))
    plt.close("all")


_TOOLS = ("pdftotext", "pdfinfo", "pdfimages", "pdftoppm")
#: the command line print_pdf ran before the DevTools pipe (its flags, verbatim)
_PREVIOUS_FLAGS = ("--headless", "--disable-gpu", "--disable-background-networking",
                   "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
                   "--disable-extensions", "--disable-default-apps", "--mute-audio",
                   "--no-pdf-header-footer", "--run-all-compositor-stages-before-draw",
                   "--virtual-time-budget=30000")


@pytest.mark.skipif(sys.platform != "linux", reason="Linux only")
def test_pdf_of_the_started_browser_equals_the_command_line_print(tmp_path):
    from torsionlab.reporting import pipeline
    exe = pipeline.find_chromium()
    if exe is None or not all(shutil.which(t) for t in _TOOLS):
        pytest.skip("chromium/poppler-utils missing")
    from torsionlab.reporting.nbtools import figure_html
    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.plot([0, 1, 2], [0, 1, 4], label="x²")
    ax.legend()
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=100)
    plt.close(fig)
    body = ("<html><head><title>t</title><!-- Load mathjax --><!-- End of mathjax configuration -->"
            "</head><body><h1>Section</h1><p>Eq. 7: $\\mathbf J\\ddot\\varphi + \\mathbf K\\varphi = T$ "
            "and $$\\omega = k\\Omega$$</p>"
            + figure_html(png.getvalue(), "A caption.", "f")
            + "<table><tr><th>a</th><th>b</th></tr><tr><td>1</td><td>2</td></tr></table>"
            + "<p style='page-break-before: always'>page two</p></body></html>")
    page = tmp_path / "p.html"
    page.write_text(pipeline._postprocess_html(body, "t"), encoding="utf-8")
    new, old = tmp_path / "new.pdf", tmp_path / "old.pdf"
    pipeline.print_pdf(page, new)
    with tempfile.TemporaryDirectory() as profile:  # the previous path: the command line
        cmd = [exe, *_PREVIOUS_FLAGS, f"--user-data-dir={profile}", f"--print-to-pdf={old}",
               page.resolve().as_uri()]
        if hasattr(__import__("os"), "geteuid") and __import__("os").geteuid() == 0:
            cmd.insert(1, "--no-sandbox")
        subprocess.run(cmd, capture_output=True, timeout=120, check=True,
                       env={"HOME": profile, "PATH": "/usr/bin:/bin"})

    def run(*a):
        return subprocess.run(a, capture_output=True, check=True).stdout

    def pages(p):
        return [ln for ln in run("pdfinfo", str(p)).decode().splitlines() if ln.startswith(("Pages", "Page size"))]
    assert pages(new) == pages(old) and "2" in pages(new)[0]
    text = run("pdftotext", str(new), "-")
    assert text == run("pdftotext", str(old), "-") and b"page two" in text
    assert run("pdfimages", "-list", str(new)) == run("pdfimages", "-list", str(old))
    for p in (new, old):
        run("pdftoppm", "-r", "50", "-png", str(p), str(tmp_path / p.stem))
    shots = sorted(tmp_path.glob("new-*.png"))
    assert len(shots) == 2
    for s in shots:  # the same pixels
        assert s.read_bytes() == (tmp_path / s.name.replace("new", "old")).read_bytes()


def test_worker_kernel_freeze_moves_the_preloaded_objects_out_of_the_collector():
    from torsionlab.reporting import pipeline
    code = ("import gc, numpy\n" + pipeline._KERNEL_FREEZE
            + "print(gc.get_freeze_count() > 10000, '__gc' in dir())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["True", "False"]


@pytest.mark.skipif(sys.platform != "linux", reason="Linux only")
def test_a_browser_that_exits_fails_with_a_report_error(tmp_path):
    from torsionlab.reporting import pipeline
    page = tmp_path / "p.html"
    page.write_text("<html><body>x</body></html>")
    with pytest.raises(pipeline.ReportError, match="chromium exited while"):
        pipeline.print_pdf(page, tmp_path / "p.pdf", timeout=20, browser=pipeline.Chromium("/bin/false"))
    assert not (tmp_path / "p.pdf").exists()
