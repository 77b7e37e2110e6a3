"""Small helpers every notebook uses: repository paths and saving figures/tables.

Notebooks run from ``notebooks/`` (Jupyter, nbval) or from anywhere
(papermill); paths in their ``parameters`` cell are relative to the
repository root and resolved with :func:`repo_path`. Figures are saved as PNG
and SVG and tables as CSV into the output folder set by
:func:`set_output_dir` (the notebook's ``output_dir`` parameter); with no
output folder set, nothing is written (interactive use, nbval).
"""
from __future__ import annotations

import os
from typing import Mapping
from pathlib import Path

__all__ = ["repo_root", "repo_path", "set_output_dir", "save_figure", "save_table", "show_figure",
           "show_table", "show_markdown", "figure_html", "table_html"]

_OUTPUT_DIR: Path | None = None


def repo_root() -> Path:
    """The repository root: ``$TORSIONLAB_ROOT`` or the folder holding ``pyproject.toml``."""
    env = os.environ.get("TORSIONLAB_ROOT")
    if env:
        return Path(env).resolve()
    here = Path(__file__).resolve()
    for parent in here.parents:
        if (parent / "pyproject.toml").exists() and (parent / "lib" / "torsionlab").is_dir():
            return parent
    return Path.cwd()


def repo_path(path: str | os.PathLike) -> Path:
    """Resolve ``path`` against the repository root unless it is absolute."""
    p = Path(path)
    return p if p.is_absolute() else repo_root() / p


def set_output_dir(path: str | os.PathLike | None) -> Path | None:
    """Set (and create) the folder where :func:`save_figure`/:func:`save_table` write.

    ``None`` or ``""`` switches saving off.
    """
    global _OUTPUT_DIR
    if not path:
        _OUTPUT_DIR = None
        return None
    _OUTPUT_DIR = repo_path(path)
    (_OUTPUT_DIR / "figures").mkdir(parents=True, exist_ok=True)
    (_OUTPUT_DIR / "tables").mkdir(parents=True, exist_ok=True)
    return _OUTPUT_DIR


def _render_once(fig, pad_inches: float = 0.1):
    """Lay ``fig`` out once and return its tight bounding box [in] (padded like ``bbox_inches="tight"``).

    ``savefig(bbox_inches="tight")`` draws the figure twice per format (a layout pass to find the
    tight box, then the output) and runs a layout engine (constrained/tight layout) in each
    pass. Here the layout runs once, the engine is then switched off (the positions stay), and
    every format is saved with the fixed box: each format is rendered exactly once.
    (:func:`_render_png` does better when a PNG is wanted: its one draw is also the layout pass.)
    """
    fig.draw_without_rendering()
    bbox = fig.get_tightbbox().padded(pad_inches)
    fig.set_layout_engine("none")
    return bbox


#: zlib level of the figures' PNG (PIL's default is 6): level 2 encodes the report's figures in
#: half the time (0.6 s CPU less in a gear report), the files are 6 % larger, the pixels the same.
PNG_COMPRESS_LEVEL = 2


def _render_png(fig, dpi: int = 150, pad_inches: float = 0.1):
    """PNG bytes of ``fig`` at ``dpi`` cropped to its tight box, from ONE draw; and that box [in].

    The figure is drawn once on an Agg canvas at ``dpi``: that draw runs the layout engine
    (constrained/tight layout), so no separate layout pass is needed (:func:`_render_once`
    costs a full draw without rasterising). The tight box (padded like ``bbox_inches="tight"``)
    is measured on that draw and the pixels are cropped to it (areas of the box outside the
    figure get the figure's face colour, as ``savefig`` pads them). The layout engine is then
    switched off, so a following ``savefig`` with the returned box (the SVG) keeps exactly these
    positions and renders once. The PNG is encoded as ``savefig`` encodes it
    (:func:`matplotlib.image.imsave`, ``dpi`` in the file, no ``Software`` entry) but with the
    faster deflate level :data:`PNG_COMPRESS_LEVEL` (the same pixels); it differs
    from ``savefig(bbox_inches=box)`` only by the crop's alignment to whole pixels (the box's
    origin rounded to the pixel grid, at most half a pixel).
    """
    import io

    import numpy as np
    from matplotlib import colors as mcolors
    from matplotlib import image as mimage
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    old_canvas, old_dpi = fig.canvas, fig.dpi
    canvas = old_canvas if isinstance(old_canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    try:
        fig.dpi = dpi
        best = _watch_best_legends(fig)
        try:
            canvas.draw()                  # layout engine + rasterisation, once
        finally:
            _fix_best_legends(best)
        renderer = canvas.get_renderer()
        bbox = fig.get_tightbbox(renderer).padded(pad_inches)
        buf = np.asarray(canvas.buffer_rgba())
        h, w = buf.shape[:2]
        x0, x1 = round(bbox.x0 * dpi), round(bbox.x1 * dpi)
        top, bottom = round(h - bbox.y1 * dpi), round(h - bbox.y0 * dpi)
        face = np.array(mcolors.to_rgba(fig.get_facecolor()), float)
        out = np.empty((bottom - top, x1 - x0, 4), np.uint8)
        out[...] = np.round(255 * face).astype(np.uint8)
        sy0, sy1, sx0, sx1 = max(top, 0), min(bottom, h), max(x0, 0), min(x1, w)
        if sy1 > sy0 and sx1 > sx0:
            out[sy0 - top:sy1 - top, sx0 - x0:sx1 - x0] = buf[sy0:sy1, sx0:sx1]
        png = io.BytesIO()
        mimage.imsave(png, out, format="png", origin="upper", dpi=dpi,
                      metadata={"Software": None}, pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
    finally:
        fig.dpi = old_dpi
        if canvas is not old_canvas:
            fig.set_canvas(old_canvas)
    fig.set_layout_engine("none")
    return png.getvalue(), bbox


def _watch_best_legends(fig) -> list:
    """Record where each ``loc="best"`` legend of ``fig`` is placed by the next draw.

    A "best" legend searches its position (the 9 anchored places, scored against every data
    vertex) at every draw and every tight-box query: for a figure that is drawn for the PNG,
    measured and drawn again for the SVG, that search runs three or more times. During the PNG's
    draw each such legend records the anchor code its last search chose (the final draw's);
    :func:`_fix_best_legends` then fixes the legend at that code, which gives the very position
    the search found (the search returns the anchored box of the code it picks), so the
    tight box and the SVG no longer search. The PNG's draw itself is unchanged.
    """
    from matplotlib.legend import Legend
    watched = []
    for leg in fig.findobj(Legend):
        if getattr(leg, "_loc", None) != 0 or not getattr(leg, "isaxes", False):
            continue
        found = {}

        def search(width, height, renderer, _leg=leg, _found=found, _orig=leg._find_best_position):
            l, b = _orig(width, height, renderer)
            from matplotlib.transforms import Bbox
            box = Bbox.from_bounds(0, 0, width, height)
            _found.clear()
            for idx in range(1, len(_leg.codes)):  # the code whose anchored box the search chose
                x, y = _leg._get_anchored_bbox(idx, box, _leg.get_bbox_to_anchor(), renderer)
                if x == l and y == b:
                    _found["code"] = idx
                    break
            return l, b
        leg._find_best_position = search   # instance attribute: this legend only
        watched.append((leg, found))
    return watched


def _fix_best_legends(watched) -> None:
    """Undo :func:`_watch_best_legends`; fix each legend at the code its last search chose."""
    for leg, found in watched:
        leg.__dict__.pop("_find_best_position", None)
        if "code" in found:
            leg._set_loc(found["code"])


def save_figure(fig, name: str) -> list[Path]:
    """Save ``fig`` as ``figures/<name>.png`` and ``.svg``; returns the paths written.

    One draw gives the layout, the tight box and the PNG (:func:`_render_png`); the SVG is
    then rendered once with that box.
    """
    if _OUTPUT_DIR is None:
        return []
    png, bbox = _render_png(fig)
    p = _OUTPUT_DIR / "figures" / f"{name}.png"
    p.write_bytes(png)
    return [p, _save_format(fig, _OUTPUT_DIR / "figures" / f"{name}.svg", "svg", name, bbox)]


def _save_format(fig, target, ext: str, name: str, bbox, dpi: int = 150):
    """One format of ``fig`` into ``target`` (path or file object) with the fixed ``bbox``.

    Fixed metadata and (SVG) a fixed hash salt for the clip-path/glyph ids keep the output
    byte-reproducible between builds.

    The figure is saved without a layout engine: the layout has run (:func:`_render_png` or
    :func:`_render_once` fixed the positions and left only matplotlib's place-holder engine),
    and with any engine set, even that place-holder, ``savefig`` first draws the whole figure
    once more without output ("to make sure constrained layout works") before the draw that
    writes the file: half the cost of an SVG. The PNG is unchanged; the SVG is the same
    drawing (the same markup, coordinates within 1e-5 pt; clip-path ids and last digits may
    differ: ``tests/test_report_fastpaths.py``).
    """
    import matplotlib
    meta = {"Date": None} if ext == "svg" else {"Software": None}
    engine = fig.get_layout_engine()
    if engine is not None and not isinstance(engine, _placeholder_engine()):
        raise ValueError("the figure's layout has not been fixed (_render_png/_render_once first)")
    fig._layout_engine = None   # no engine: savefig's dry draw is skipped (restored below)
    try:
        with matplotlib.rc_context({"svg.hashsalt": f"torsionlab:{name}"}):
            kw = {"dpi": dpi} if ext == "png" else {}  # SVG: vector, the figure's own dpi (as before)
            fig.savefig(target, format=ext, bbox_inches=bbox, metadata=meta, **kw)
    finally:
        fig._layout_engine = engine
    return target


def _placeholder_engine():
    from matplotlib.layout_engine import PlaceHolderLayoutEngine
    return PlaceHolderLayoutEngine


def save_table(df, name: str, index: bool = False) -> Path | None:
    """Save a DataFrame as ``tables/<name>.csv``; returns the path or ``None``."""
    if _OUTPUT_DIR is None:
        return None
    p = _OUTPUT_DIR / "tables" / f"{name}.csv"
    df.to_csv(p, index=index)
    return p


# --------------------------------------------------------------- report presentation
# Figures and tables are shown in the report as <figure>/<table> elements with a
# caption; the pipeline numbers them ("Figure 3", "Table 5") in document order.
#: Width of the printed page in characters of the report's table font (A4, 15 mm margins,
#: 8.5 pt): wider tables are split into column groups by :func:`show_table`.
TABLE_WIDTH_CHARS = 110


def _html_escape(s) -> str:
    return (str(s).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            .replace('"', "&quot;"))


def figure_html(png: bytes, caption: str, name: str = "", paper_figure: int | None = None) -> str:
    """``<figure>`` with the PNG inlined and a captioned, to-be-numbered ``<figcaption>``."""
    import base64
    tag = f" (paper Fig. {paper_figure})" if paper_figure else ""
    data = base64.b64encode(png).decode("ascii")
    return (f'<figure class="tl-figure" id="fig-{_html_escape(name)}">'
            f'<img src="data:image/png;base64,{data}" alt="{_html_escape(name)}"/>'
            f'<figcaption><span class="tl-fignum">Figure</span>{tag}. {caption}</figcaption></figure>')


def show_figure(fig, name: str, caption: str, paper_figure: int | None = None, dpi: int = 150):
    """Save ``fig`` (PNG + SVG, each rendered once) and show the saved PNG with its caption.

    Replaces ``save_figure`` + ``plt.show()`` (which renders the figure a third
    time for the inline output): the PNG bytes written to ``figures/<name>.png``
    are the ones embedded in the notebook output. Closes the figure.

    Parameters
    ----------
    fig : matplotlib Figure
    name : str
        File stem in ``figures/``.
    caption : str
        Caption text (Markdown-free HTML; maths as ``$…$`` is typeset).
    paper_figure : int, optional
        The paper's figure number this figure reproduces (caption says so).
    """
    import matplotlib.pyplot as plt
    from IPython.display import HTML, display
    png, bbox = _render_png(fig, dpi)       # one draw: layout, tight box and the PNG
    if _OUTPUT_DIR is not None:
        (_OUTPUT_DIR / "figures" / f"{name}.png").write_bytes(png)
        _save_format(fig, _OUTPUT_DIR / "figures" / f"{name}.svg", "svg", name, bbox, dpi=dpi)
    plt.close(fig)
    display(HTML(figure_html(png, caption, name, paper_figure)))


def _fmt_number(v, digits: int | None) -> str:
    import math

    import numpy as np
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return f"{int(v)}"
    if isinstance(v, (float, np.floating)):
        x = float(v)
        if digits is not None:
            s = f"{x:.{digits}f}"
        else:  # 3-4 significant digits, no exponent for the usual engineering magnitudes
            a = abs(x)
            if a == 0:
                return "0"
            if a >= 1e6 or a < 1e-3:
                return f"{x:.3g}"
            dec = 0 if a >= 100 else 1 if a >= 10 else 2 if a >= 1 else 3
            s = f"{x:.{dec}f}"
        return "0" if s.strip("-0.") == "" and s.startswith("-") else s
    return str(v)


def table_html(df, caption: str, digits: Mapping | None = None, max_chars: int = TABLE_WIDTH_CHARS,
               key_columns: int = 1) -> str:
    """Formatted HTML table(s) without index; split into column groups wider than the page.

    Parameters
    ----------
    df : pandas.DataFrame
        Column names carry the units, e.g. ``"speed [r/min]"``.
    caption : str
    digits : mapping, optional
        Decimals per column (default: 3–4 significant digits).
    max_chars : int
        Estimated printable width in characters; a wider table is split into
        parts that repeat the first ``key_columns`` columns.
    """
    digits = dict(digits or {})
    cols = list(df.columns)
    cells = {c: [_fmt_number(v, digits.get(c)) for v in df[c].tolist()] for c in cols}

    def width(c):  # printed width in characters: headers and prose cells wrap at spaces
        head = max((len(w) for w in str(c).split()), default=1)
        body = [len(s) if not (" " in s and len(s) > 14) else min(len(s), 16) for s in cells[c]]
        return max([head] + body) + 2

    keys, rest = cols[:key_columns], cols[key_columns:]
    parts, cur = [], []
    base = sum(width(c) for c in keys)
    for c in rest:
        if cur and base + sum(width(x) for x in cur) + width(c) > max_chars:
            parts.append(cur)
            cur = []
        cur.append(c)
    parts.append(cur)
    html = []
    for i, part in enumerate(parts):
        use = keys + part
        cap = caption if len(parts) == 1 else f"{caption} (part {i + 1} of {len(parts)})"
        head = "".join(f"<th>{_html_escape(c)}</th>" for c in use)
        text_cols = {c for c in use if any(" " in s and len(s) > 14 for s in cells[c])}
        body = "".join("<tr>" + "".join(
            (f'<td class="tl-text">' if c in text_cols else "<td>") + f"{_html_escape(cells[c][r])}</td>"
            for c in use) + "</tr>" for r in range(len(df)))
        html.append(f'<table class="tl-table"><caption><span class="tl-tabnum">Table</span>. '
                    f'{cap}</caption><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>')
    return "\n".join(html)


def show_table(df, caption: str, name: str | None = None, digits: Mapping | None = None,
               key_columns: int = 1, csv=None):
    """Show a formatted, captioned table (no index, units in the headers); save it as CSV.

    Parameters
    ----------
    df : pandas.DataFrame
        What is printed (column names with units).
    caption : str
    name : str, optional
        CSV stem in ``tables/`` (``csv`` or ``df`` at full precision).
    digits : mapping, optional
        Decimals per column.
    key_columns : int
        Columns repeated in every part of a split (too wide) table.
    csv : pandas.DataFrame, optional
        What is saved (default ``df``).
    """
    from IPython.display import HTML, display
    if name:
        save_table(df if csv is None else csv, name)
    display(HTML(table_html(df, caption, digits, key_columns=key_columns)))


def show_markdown(text: str):
    """Show generated prose (numbers computed from the results) as Markdown."""
    from IPython.display import Markdown, display
    display(Markdown(text))
