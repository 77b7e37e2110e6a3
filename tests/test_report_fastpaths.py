"""The report build's fast paths give what the slow paths give.

* a figure's PNG from one draw (:func:`nbtools._render_png`) against ``savefig`` with the tight
  box of a separate layout pass (the previous path): same size to a pixel, same picture;
* a figure's SVG saved without savefig's dry draw against the previous ``savefig`` (place-holder
  layout engine set, so matplotlib draws once more before writing): the same drawing;
* the peak synthesis over orders (:func:`torsionlab.forced.harmonic.synthesize`: contiguous cycle
  matrix, small speed blocks, the Newton steps' invariants hoisted) against the previous code:
  equal to the bit;
* ``identify_series(known=...)`` reuses an identification without changing the series;
* the pipeline leaves prose about the paper's train out of a foreign train's report only.
"""
import io
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


def _figure(layout):
    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(6.4, 3.0), layout=layout)
    x = np.linspace(0, 10, 200)
    for a in ax:
        a.plot(x, np.sin(x), label="sin")
        a.set(xlabel="speed [r/min]", ylabel="stress [MPa]", title="a title")
        a.legend()
    return fig


@pytest.mark.parametrize("layout", ["constrained", "tight", None])
def test_one_draw_png_equals_savefig_with_the_tight_box(layout):
    import matplotlib.image as mimage
    import matplotlib.pyplot as plt
    from torsionlab.reporting import nbtools
    old_fig, new_fig = _figure(layout), _figure(layout)
    bbox_old = nbtools._render_once(old_fig)
    buf = io.BytesIO()
    nbtools._save_format(old_fig, buf, "png", "x", bbox_old, dpi=150)
    png_new, bbox_new = nbtools._render_png(new_fig, 150)
    a = mimage.imread(io.BytesIO(buf.getvalue()))
    b = mimage.imread(io.BytesIO(png_new))
    # the same box (layout at the print resolution instead of the figure's: text extents may
    # differ by a fraction of a pixel) and the same image size to one pixel
    assert np.allclose(bbox_old.bounds, bbox_new.bounds, atol=2 / 150)
    assert abs(a.shape[0] - b.shape[0]) <= 1 and abs(a.shape[1] - b.shape[1]) <= 1
    h, w = min(a.shape[0], b.shape[0]), min(a.shape[1], b.shape[1])
    # the same picture: a sub-pixel shift of anti-aliased lines only (the mean over all pixels)
    assert np.abs(a[:h, :w] - b[:h, :w]).mean() < 0.02
    # the layout engine is off afterwards: the SVG keeps these positions
    assert new_fig.get_layout_engine() is None or type(new_fig.get_layout_engine()).__name__ == "PlaceHolderLayoutEngine"
    assert new_fig.dpi == old_fig.dpi
    plt.close("all")


def _svg_parts(text: str):
    """An SVG's text split into (markup without numbers, the numbers), clip-path ids renamed in
    order of appearance.

    matplotlib names a clip path by a hash of its rectangle at full float precision; one draw
    more or less before the output changes the last bits of a few transforms, so an id, the
    last written digit of a coordinate (1e-6 pt) or the sign of a zero may differ.
    """
    import re
    ids = {}
    text = re.sub(r"\bp[0-9a-f]{10}\b", lambda m: ids.setdefault(m.group(0), f"clip{len(ids)}"), text)
    num = re.compile(r"(?<![\w#.])-?\d+(?:\.\d+)?(?:e[-+]?\d+)?(?![\w.])")
    return num.sub("#", text), np.array([float(x) for x in num.findall(text)])


@pytest.mark.parametrize("layout", ["constrained", "tight", None])
def test_svg_without_the_dry_draw_is_the_same_drawing(layout):
    import matplotlib
    import matplotlib.pyplot as plt
    from torsionlab.reporting import nbtools
    old_fig, new_fig = _figure(layout), _figure(layout)
    for f in (old_fig, new_fig):
        f.axes[0].set_xticks(np.arange(0, 11), [f"J{i}" for i in range(11)], rotation=90)
    _, bbox_old = nbtools._render_png(old_fig, 150)
    _, bbox_new = nbtools._render_png(new_fig, 150)
    assert bbox_old.bounds == bbox_new.bounds
    old = io.BytesIO()
    with matplotlib.rc_context({"svg.hashsalt": "torsionlab:x"}):   # the previous path
        old_fig.savefig(old, format="svg", bbox_inches=bbox_old, metadata={"Date": None})
    new = io.BytesIO()
    nbtools._save_format(new_fig, new, "svg", "x", bbox_new)
    assert new_fig.get_layout_engine() is old_fig.get_layout_engine() or \
        type(new_fig.get_layout_engine()) is type(old_fig.get_layout_engine())   # restored
    (ma, xa), (mb, xb) = _svg_parts(old.getvalue().decode()), _svg_parts(new.getvalue().decode())
    assert ma == mb                                      # the same elements, attributes, text
    assert xa.shape == xb.shape and np.allclose(xa, xb, rtol=0, atol=1e-5)   # positions [pt]
    plt.close("all")


def test_svg_refuses_a_figure_whose_layout_is_not_fixed():
    import matplotlib.pyplot as plt
    from torsionlab.reporting import nbtools
    fig = _figure("constrained")
    with pytest.raises(ValueError, match="layout"):
        nbtools._save_format(fig, io.BytesIO(), "svg", "x", None)
    plt.close("all")


def _synthesize_previous(x, k, block=64):
    """:func:`torsionlab.forced.harmonic.synthesize` ("peak", 720° cycle) as it was (the reference)."""
    from torsionlab.forced.harmonic import _cycle_grid, common_cycle
    cyc = common_cycle(k)
    N = _cycle_grid(k, cyc)
    alpha = 2.0 * np.pi * cyc * np.arange(N) / N
    E = np.exp(1j * np.outer(k, alpha))
    out = np.empty((x.shape[0], x.shape[2]))
    h = 2.0 * np.pi * cyc / N
    for a in range(0, x.shape[0], block):
        xb = x[a:a + block]
        vals = np.matmul(E.real.T, xb.real) - np.matmul(E.imag.T, xb.imag)
        av = np.abs(vals)
        j = np.argmax(av, axis=1)
        ca = alpha[j].copy()
        for _ in range(4):
            e = np.exp(1j * k[None, :, None] * ca[:, None, :])
            d1 = np.real(1j * k[None, :, None] * xb * e).sum(axis=1)
            d2 = np.real(-(k[None, :, None] ** 2) * xb * e).sum(axis=1)
            step = np.where(d2 != 0, -d1 / np.where(d2 != 0, d2, 1.0), 0.0)
            ca = ca + np.clip(step, -h, h)
        e = np.exp(1j * k[None, :, None] * ca[:, None, :])
        refined = np.abs(np.real(xb * e).sum(axis=1))
        out[a:a + block] = np.maximum(refined, av.max(axis=1))
    return out


def test_peak_synthesis_equals_the_previous_code_to_the_bit():
    from torsionlab import load_model
    from torsionlab.excitation import load_engine
    from torsionlab.forced import forced_response, speed_grid
    from torsionlab.forced.harmonic import synthesize
    pt = load_model(ROOT / "data" / "paper_powertrain.yaml")
    eng = load_engine(ROOT / "data" / "engine_v12.yaml")
    r = forced_response(pt.for_gear("6"), eng, speed_grid(600.0, 2200.0, 131), max_order=12.0)
    rng = np.random.default_rng(7)
    cases = [r.quantity(q)[0] for q in ("torque", "stress", "angle")]
    cases.append(rng.normal(size=(37, r.orders.size, 5)) + 1j * rng.normal(size=(37, r.orders.size, 5)))
    cases.append(np.asfortranarray(cases[0]))
    for x in cases:
        # the previous code on a C-ordered copy: equal to the bit (numpy's elementwise loops round
        # the last bit by memory layout, so the new code makes each block C-ordered)
        ref = _synthesize_previous(np.ascontiguousarray(x), r.orders)
        assert np.array_equal(synthesize(x, r.orders, "peak"), ref)
        assert np.array_equal(synthesize(x, r.orders, "peak", block=64), ref)
        assert np.array_equal(synthesize(x, r.orders, "peak", block=5), ref)
        # and the previous code on x as it is (the stress array is not C-ordered): to rounding
        assert np.allclose(synthesize(x, r.orders, "peak"), _synthesize_previous(x, r.orders),
                           rtol=1e-14, atol=0)


def test_reused_html_exporter_gives_the_html_of_a_new_one():
    import nbformat
    from torsionlab.reporting import pipeline
    from torsionlab.reporting.document import html_cell

    def nb(i):
        cells = [nbformat.v4.new_markdown_cell(f"# Title {i}\n\nSome $x_{i}$ maths and a list:\n\n* a\n* b"),
                 html_cell(f"<table class='tl-table'><caption><span class='tl-tabnum'>Table</span>. t{i}"
                           "</caption><tr><td>1</td></tr></table>"),
                 nbformat.v4.new_code_cell("print(1)", metadata={"tags": ["remove-cell"]})]
        return nbformat.v4.new_notebook(cells=cells)
    pipeline._EXPORTER = None
    for i in range(3):                     # the second and third export reuse the exporter
        node = nb(i)
        fresh = pipeline._postprocess_html(pipeline._exporter().from_notebook_node(node)[0], f"t{i}")
        assert pipeline.export_html(node, f"t{i}") == fresh
    assert pipeline._EXPORTER is not None


def test_png_at_the_fast_deflate_level_has_the_same_pixels():
    import matplotlib.pyplot as plt
    from PIL import Image
    from torsionlab.reporting import nbtools
    fig = _figure("constrained")
    png, _ = nbtools._render_png(fig, 150)
    img = Image.open(io.BytesIO(png))
    assert img.info.get("dpi") and round(img.info["dpi"][0]) == 150 and "Software" not in img.info
    pixels = np.asarray(img)
    again = io.BytesIO()
    Image.fromarray(pixels).save(again, format="png")          # PIL's default level 6
    assert np.array_equal(np.asarray(Image.open(again)), pixels)
    assert 0.8 < len(again.getvalue()) / len(png) < 1.0          # a little larger at level 2
    plt.close("all")


def test_forced_response_quantities_kept_read_only_and_equal_to_the_properties():
    from torsionlab import load_model
    from torsionlab.excitation import load_engine
    from torsionlab.forced import forced_response, speed_grid
    pt = load_model(ROOT / "data" / "paper_powertrain.yaml")
    eng = load_engine(ROOT / "data" / "engine_v12.yaml")
    r = forced_response(pt.for_gear("6"), eng, speed_grid(800.0, 2000.0, 17), max_order=6.0)
    for name, prop, locs in [("stress", r.stress, r.stress_elements),
                             ("torque", r.element_torque, r.element_names),
                             ("angle", r.node_angle, r.node_names)]:
        x, names, _ = r.quantity(name)
        assert np.array_equal(x, prop) and names == locs
        assert r.quantity(name)[0] is x and not x.flags.writeable     # computed once, kept
        names.append("changed")                                      # the caller's own list
        assert r.quantity(name)[1] == locs
        with pytest.raises(ValueError):
            x[0, 0, 0] = 0.0


def test_catalogue_ranking_without_barred_ranges_is_the_same_table():
    """Notebook 60 ranks the catalogue with ``barred=False``: the ranking does not use the barred
    ranges, so the table and every component row are those of the full assessment."""
    import pandas as pd
    from torsionlab import load_model
    from torsionlab.assessment.selection import load_catalogue, rank_catalogue, selection_settings
    from torsionlab.excitation import load_engine
    pt = load_model(ROOT / "data" / "paper_powertrain.yaml")
    eng = load_engine(ROOT / "data" / "engine_v12.yaml")
    sel = selection_settings(pt)
    cat = load_catalogue(sel["catalogue"])
    small = {**cat, "sizes": cat["sizes"][:2]}
    kw = dict(engine=eng, gears=["6"], load_cases=["full", "idle"], n_speeds=60,
              exclude=sel["engine_side"], verdict_gears=["6"])
    full, res_full = rank_catalogue(pt, small, **kw)
    fast, res_fast = rank_catalogue(pt, small, barred=False, **kw)
    pd.testing.assert_frame_equal(fast, full)
    assert any(r.barred_speed_ranges_rpm.get("6") for r in res_full.values())   # there are some
    for name, r in res_fast.items():
        pd.testing.assert_frame_equal(r.components, res_full[name].components)
        assert r.damage == res_full[name].damage and r.verdict == res_full[name].verdict
        assert r.barred_speed_ranges_rpm == {} and r.barred_details == {} and not r.barred_computed
        assert "barred speed ranges not computed" in r.summary_line()


def test_identify_series_reuses_a_known_result():
    from torsionlab.identification.pipeline import identify, identify_series
    # (the report reuses its T500 result; the two cheapest records of the series here)
    paths = [ROOT / "data/bench/raw_stepped_up_T4000.csv", ROOT / "data/bench/raw_stepped_up_T2000.csv",
             ROOT / "data/bench/raw_stepped_up_T3000.csv"]
    df_slow, fit_slow = identify_series(paths, 28.0)
    known = {paths[1]: identify(paths[1], inertia=28.0)}
    df_fast, fit_fast = identify_series(paths, 28.0, known=known)
    assert df_fast.equals(df_slow)
    assert fit_fast.to_dict() == fit_slow.to_dict()


def test_paper_train_prose_only_in_the_paper_train_report(tmp_path):
    import nbformat

    from torsionlab import load_model
    from torsionlab.reporting.pipeline import PAPER_TRAIN_TAG, is_paper_train, report_source
    assert is_paper_train(load_model(ROOT / "data/paper_powertrain.yaml"))
    assert not is_paper_train(load_model(ROOT / "data/examples/marine_v12_propulsion.yaml"))
    nb40 = ROOT / "notebooks/40_sensitivity.ipynb"
    tagged = [c for c in nbformat.read(nb40, as_version=4).cells
              if PAPER_TRAIN_TAG in c.metadata.get("tags", [])]
    assert tagged and all(c.cell_type == "markdown" for c in tagged)  # prose only: binds nothing
    kept = nbformat.read(report_source(nb40, tmp_path / "p"), as_version=4).cells
    dropped = nbformat.read(report_source(nb40, tmp_path / "f", paper_train=False), as_version=4).cells
    assert len(kept) - len(dropped) == len(tagged)
    assert not any(PAPER_TRAIN_TAG in c.metadata.get("tags", []) for c in dropped)


def test_yaml_cache_returns_independent_copies_and_never_caches_errors():
    from torsionlab import _validate
    from torsionlab.errors import ModelError
    text = "name: x\nnodes:\n  - {name: a, inertia: 1.0}\n"
    a = _validate.load_yaml(text)
    a["nodes"][0]["inertia"] = 99.0            # a caller's change ...
    b = _validate.load_yaml(text)
    assert b == _validate._parse_yaml(text)      # ... does not reach the next reader
    assert b["nodes"][0]["inertia"] == 1.0
    bad = "a: 1\na: 2\n"
    for _ in range(2):
        with pytest.raises(ModelError, match="duplicate key"):
            _validate.load_yaml(bad)


@pytest.mark.validate
def test_estimator_comparison_of_the_report_over_eight_seeds():
    """The identification section's estimator comparison at the full 8 seeds per family (the
    report runs the first 4 of the same seeds): the harmonic-balance estimator never fails,
    recovers f0 within 1 % and zeta within 10 % on every seed (the dotted lines of the report's
    figure), beats the paper's method in f0 (median), and the report's rows are these rows."""
    import json

    import pandas as pd

    from torsionlab.identification.compare import compare_estimators
    families = ["amp_nearly_linear_up", "amp_nearly_linear_down", "amp_hardening_up",
                "amp_hardening_down", "amp_softening_up", "amp_softening_down"]
    for fam in families:
        tr = json.loads((ROOT / "data" / "bench" / f"{fam}.truth.json").read_text())
        full = compare_estimators(tr["clean_frequency_hz"], tr["clean_amplitude_rad"], tr, 0.03,
                                  range(8), family=fam)
        hb = full[full.method == "harmonic_balance"]
        pp = full[full.method == "paper"]
        assert not hb.failed.any(), fam
        assert (hb.err_f0.abs() < 0.01).all() and (hb.err_zeta.abs() < 0.10).all(), fam
        assert hb.err_f0.abs().median() < pp.err_f0.abs().median(), fam
        part = compare_estimators(tr["clean_frequency_hz"], tr["clean_amplitude_rad"], tr, 0.03,
                                  range(4), family=fam)
        pd.testing.assert_frame_equal(part, full[full.seed < 4].reset_index(drop=True))


def test_cover_states_the_assessed_and_the_plotted_load_cases():
    """One consistent statement: the verdict's set (the limits file, expanded) and the plots'
    subset, with whether every plotted case is an assessed one."""
    from torsionlab import load_model
    from torsionlab.reporting.document import _load_case_rows
    from torsionlab.reporting.study import resolve_study
    model = ROOT / "data/paper_powertrain.yaml"
    pt = load_model(model)
    import re

    def text(rows):  # the cells' text (model strings are wrapped against MathJax)
        return {k: re.sub(r"<[^>]+>", "", v) for k, v in rows}
    rows = text(_load_case_rows(resolve_study(model), pt))
    verdict = rows["Load cases of the assessment (the verdict)"]
    assert "17 cases" in verdict and "misfire of each cylinder in turn" in verdict
    plots = rows["Load cases of the response plots and tables"]
    assert "full (load 1)" in plots and "each of them one of the assessment's cases" in plots
    odd = resolve_study(model, {"load_cases": ["full", "part@0.3"]})
    assert "part@0.3 not among the assessment's cases" in \
        text(_load_case_rows(odd, pt))["Load cases of the response plots and tables"]
