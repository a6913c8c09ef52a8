"""How results show in Jupyter: a short ``repr`` (no arrays) and a ``_repr_html_`` (a summary
table and the result's main figure inline as a PNG).

The result classes (:class:`~dualgrasp.compare.crosscheck.CrossCheck`,
:class:`~dualgrasp.dual.gsi.GsiCurve`, :class:`~dualgrasp.dual.gsi.GsiMap`,
:class:`~dualgrasp.diagnosis.diagnose.Diagnosis`) delegate to the functions here, so the
rendering lives in one module and the classes stay about their numbers. Figures are drawn on a
:class:`matplotlib.figure.Figure` (no pyplot, no global state).

Examples
--------
>>> from dualgrasp.dual.gsi import gsi_curve
>>> from dualgrasp.io.files import load_shape
>>> c = gsi_curve(load_shape("paper-quadrangle"), 30.0, samples=200)
>>> curve_repr(c)
"GsiCurve('paper-quadrangle', 30 deg, 200 samples, OGP s = 7.62 from R, GSI 0.1354, 1 graspable section)"
>>> html = curve_html(c)
>>> html.count("<table"), "data:image/png;base64," in html
(1, True)
"""

from __future__ import annotations

import base64
import io
import math
from typing import Any

from dualgrasp._escape import html_escape as _h

__all__ = [
    "inline_png",
    "crosscheck_repr",
    "crosscheck_html",
    "curve_repr",
    "curve_html",
    "map_repr",
    "map_html",
    "diagnosis_repr",
    "diagnosis_html",
]


def inline_png(fig: Any, dpi: int = 100) -> str:
    """The figure as a ``data:image/png;base64,...`` URI (no date or software in it)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def _png(draw: Any, size: tuple[float, float]) -> str:
    """``<img>`` of the figure ``draw(ax)`` draws, inline as base64 PNG."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    draw(fig.subplots())
    return f'<img src="{inline_png(fig, dpi=90)}" alt="figure" style="max-width:100%">'


def _table(rows: list[tuple[str, Any]], title: str) -> str:
    body = "".join(f"<tr><th style='text-align:left'>{_h(k)}</th><td style='text-align:left'>{_h(v)}</td></tr>" for k, v in rows)  # fmt: skip
    return f"<table><caption style='text-align:left'><b>{_h(title)}</b></caption>{body}</table>"


def _html(title: str, rows: list[tuple[str, Any]], figure: str) -> str:
    return f"<div>{_table(rows, title)}{figure}</div>"


def _g(x: float, digits: int = 4) -> str:
    return f"{x:.{digits}g}" if math.isfinite(x) else "none"


# ---- CrossCheck ----------------------------------------------------------------------


def crosscheck_repr(cc: Any) -> str:
    """One line: shape, angle, mode, pairs, methods, unexplained."""
    return (
        f"CrossCheck({cc.shape!r}, {cc.half_angle_deg:g} deg, mode={cc.mode!r}, "
        f"pairs={cc.pairs}, methods={list(cc.methods)}, unexplained={cc.unexplained})"
    )


def crosscheck_html(cc: Any) -> str:
    """Verdicts per method, disagreements by cause, and the reference oracle's map with the
    disagreements marked."""
    ref = cc.reference_method()
    rows: list[tuple[str, Any]] = [
        ("shape", cc.shape),
        ("half-angle", f"{cc.half_angle_deg:g} deg"),
        ("mode", cc.mode),
        ("pairs", f"{cc.pairs:,}"),
    ]
    for name, c in cc.method_counts().items():
        rows.append((f"method {name}", f"closure {c['closure']:,}, no {c['no_closure']:,}, undecided {c['undecided']:,}"))  # fmt: skip
    causes = {k: v for k, v in cc.causes().items() if v}
    rows.append(("disagreements by cause", ", ".join(f"{k} {v:,}" for k, v in causes.items()) or "none"))  # fmt: skip
    rows.append(("unexplained", cc.unexplained))
    top = float(max(cc.s1.max(), cc.s2.max())) if cc.samples is not None and cc.pairs else None
    fig = _png(lambda ax: cc.plot(ref, ax=ax, perimeter=top), (4.2, 4.0))
    return _html(f"CrossCheck: {cc.shape}, map of {ref}", rows, fig)


# ---- GsiCurve ------------------------------------------------------------------------


def curve_repr(c: Any) -> str:
    """One line: shape, angle, samples, the OGP and how many graspable sections."""
    k = len(c.graspable_sections)
    ogp = (
        f"OGP s = {c.optimal_s:.2f} from R, GSI {c.optimal_gsi:.4f}"
        if math.isfinite(c.optimal_s)
        else "no OGP (GSI 0 everywhere)"
    )
    return (
        f"GsiCurve({c.shape!r}, {c.half_angle_deg:g} deg, {len(c.s)} samples, {ogp}, "
        f"{k} graspable section{'' if k == 1 else 's'})"
    )


def curve_html(c: Any) -> str:
    """The OGP, sections and jumps, and the curve (Fig. 8 style)."""
    rows: list[tuple[str, Any]] = [
        ("shape", c.shape),
        ("half-angle", f"{c.half_angle_deg:g} deg (mu = {c.mu:.4g})"),
        ("base point R", f"s = {c.base:.6g} of the shape's arc length"),
        ("OGP", f"s = {_g(c.optimal_s, 6)} from R, GSI {c.optimal_gsi:.6g}"),
        (
            "graspable sections",
            ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in c.graspable_sections) or "none",
        ),  # fmt: skip
        ("GSI > 0 on", ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in c.gsi_sections) or "none"),
        ("jumps at", ", ".join(f"{d.s:.4g}" for d in c.discontinuities) or "none"),
    ]

    def draw(ax: Any) -> None:
        c.plot(ax=ax)
        ax.legend(fontsize=7)

    return _html(f"GsiCurve: {c.shape}", rows, _png(draw, (5.6, 3.4)))


# ---- GsiMap --------------------------------------------------------------------------


def map_repr(m: Any) -> str:
    """One line: shape, angle, contacts and the best pair."""
    b = m.best_pair
    best = (
        f"best s1 = {b['s1']:.4g}, s2 = {b['s2']:.4g}, GSI {b['gsi']:.4f}"
        if b["s1"] is not None
        else "no pair with GSI > 0"
    )
    return f"GsiMap({m.shape!r}, {m.half_angle_deg:g} deg, {len(m.s)} contacts, {best})"


def map_html(m: Any) -> str:
    """The best pair and the GSI matrix as an image."""
    b = m.best_pair
    rows: list[tuple[str, Any]] = [
        ("shape", m.shape),
        ("half-angle", f"{m.half_angle_deg:g} deg"),
        ("contacts", len(m.s)),
        ("graspable pairs", f"{int(m.graspable.sum()):,}"),
        (
            "best pair",
            "none"
            if b["s1"] is None
            else f"s1 = {b['s1']:.6g}, s2 = {b['s2']:.6g}, GSI {b['gsi']:.6g}",
        ),  # fmt: skip
    ]
    return _html(f"GsiMap: {m.shape}", rows, _png(lambda ax: m.plot(ax=ax), (4.2, 4.0)))


# ---- Diagnosis -----------------------------------------------------------------------


def diagnosis_repr(d: Any) -> str:
    """One line: method, pattern, how much it explains, disagreements."""
    explained = "" if d.explained is None else f", explains {d.explained:.0%}"
    return (
        f"Diagnosis({d.method!r}, pattern={d.pattern!r}{explained}, "
        f"disagreements={d.disagreements}, errors={d.errors})"
    )


def diagnosis_html(d: Any, shape: Any = None) -> str:
    """The diagnosis in words and its example pairs drawn (on ``shape`` when given)."""
    rows: list[tuple[str, Any]] = [
        ("method", d.method),
        ("pattern", d.pattern or "none (no disagreement)"),
        ("explained", "-" if d.explained is None else f"{d.explained:.0%}"),
        (
            "disagreements",
            f"{d.disagreements:,} ({d.extra:,} accepted wrongly, {d.missing:,} missed)",
        ),
        ("raised on", f"{d.errors:,} pairs"),
    ]
    words = "".join(f"<li>{_h(x)}</li>" for x in d.describe(examples=3))
    fig = _png(lambda ax: d.plot_examples(shape, ax=ax), (4.4, 4.2))
    return f"<div>{_table(rows, f'Diagnosis: {d.method}')}<ul>{words}</ul>{fig}</div>"
