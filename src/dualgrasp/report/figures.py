"""The report's figures, drawn with matplotlib from computed results (nothing computed here
but what a drawing needs, such as a cone's edge rays).

Every function returns a :class:`matplotlib.figure.Figure` built without pyplot, so no
global state or GUI backend is involved; :func:`save` writes it as SVG and PNG.
"""

from __future__ import annotations

import io
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from dualgrasp.compare.analysis import Analysis, AngleResult
from dualgrasp.compare.classify import CAUSE_COLOURS, CAUSES
from dualgrasp.dual import construction as dual
from dualgrasp.dual import gsi

__all__ = [
    "workspace",
    "example_pairs",
    "dual_space",
    "feasibility",
    "sections",
    "gsi_curves",
    "metrics_scatter",
    "audited_method",
    "save",
    "CAUSE_COLOURS",
]

_OK, _NO = "#2ca02c", "#bbbbbb"


def save(fig: Figure, directory: Path, stem: str, *, dpi: int = 110) -> dict[str, str]:
    """Write ``stem.svg`` and ``stem.png`` under ``directory``; return their relative names."""
    directory.mkdir(parents=True, exist_ok=True)
    out = {}
    for ext in ("svg", "png"):
        name = f"{stem}.{ext}"
        if ext == "svg":  # drawn to memory, written once in its canonical form
            buf = io.StringIO()
            fig.savefig(buf, format="svg", dpi=dpi, bbox_inches="tight", metadata=_metadata(ext))
            (directory / name).write_text(canonical_svg(buf.getvalue()), encoding="utf-8")
        else:
            fig.savefig(directory / name, dpi=dpi, bbox_inches="tight", metadata=_metadata(ext))
        out[ext] = name
    return out


#: A number with more decimals than an SVG coordinate keeps, in matplotlib's SVG (it writes
#: no exponents), and a negative zero standing alone; shorter numbers (the XML declaration's
#: version="1.0", a width of 0.8) are left as they are.
_SVG_NUMBER = re.compile(r"-?\d+\.\d{4,}|(?<![\w.])-0(?![\w.])")
#: Decimals an SVG coordinate keeps: a thousandth of a point, far below what a screen or a
#: printer shows, and far above the last bits in which two CPUs' kernels differ.
SVG_DECIMALS = 3


def _svg_number(m: re.Match[str]) -> str:
    text = f"{float(m.group()):.{SVG_DECIMALS}f}".rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


#: matplotlib's ids of clip paths and markers: ``p`` or ``m`` and 10 hex digits of a hash of
#: the unrounded geometry (as a reference ``#id``, or defined as ``id="..."``).
_SVG_ID = re.compile(r'(?<=[#"])([pm][0-9a-f]{10})(?=[")])')


def canonical_svg(text: str) -> str:
    """matplotlib's SVG text with every decimal number rounded to ``SVG_DECIMALS`` places,
    ``-0`` written ``0``, and the clip-path and marker ids numbered in order of appearance,
    so that the bytes of a figure do not follow the CPU's last bits (issue 30: a workspace
    figure differed between an Intel and an AMD machine; an id hashes the unrounded
    coordinates, so an axes box 1e-15 wider renamed its clip path).

    Examples
    --------
    >>> canonical_svg('<?xml version="1.0"?><path d="M 10.1234567 -0.0000001 L 3.5 -0 z"/>')
    '<?xml version="1.0"?><path d="M 10.123 0 L 3.5 0 z"/>'
    >>> canonical_svg('<g clip-path="url(#p6be72ed986)"/><clipPath id="p6be72ed986"/>')
    '<g clip-path="url(#p0)"/><clipPath id="p0"/>'
    """
    names: dict[str, str] = {}
    for m in _SVG_ID.finditer(text):
        names.setdefault(m.group(1), f"{m.group(1)[0]}{len(names)}")
    text = _SVG_ID.sub(lambda m: names[m.group(1)], text)
    return _SVG_NUMBER.sub(_svg_number, text)


def _metadata(ext: str) -> dict[str, Any]:
    # No creation date and no software string (it names the matplotlib version): the same
    # input draws byte-identical files, so the committed demo report is reproducible. SVG ids
    # are fixed by rcParams["svg.hashsalt"] (set by write_report).
    if ext == "svg":
        return {"Date": None, "Creator": None}
    return {"Software": None}


def _from_r(analysis: Analysis) -> tuple[np.ndarray, np.ndarray]:
    """Each sampled contact's CCW distance from R, and its rank in that order (the frame of
    the GSI curves: R, the base contact, at 0)."""
    per = analysis.shape.perimeter
    rel = np.mod(analysis.contacts.s - analysis.base, per)
    rank = np.empty(len(rel), dtype=np.intp)
    rank[np.argsort(rel, kind="stable")] = np.arange(len(rel))
    return rel, rank


def _corner_lines(ax: Any, corners: Any, *, both: bool) -> None:
    for c in np.asarray(corners, dtype=float):
        ax.axvline(c, color="0.45", lw=0.6, ls=":", zorder=3)
        if both:
            ax.axhline(c, color="0.45", lw=0.6, ls=":", zorder=3)


def _deg(x: float) -> str:
    return f"{x:g}\N{DEGREE SIGN}"


def _cone(ax: Any, p: np.ndarray, n: np.ndarray, theta: float, length: float, **kw: Any) -> None:
    """Draw the friction cone at p as a filled wedge along the inward normal."""
    e_minus, e_plus = dual.cone_edges(n[None, :], theta)
    a = p + length * e_minus[0]
    b = p + length * e_plus[0]
    ax.fill([p[0], a[0], b[0]], [p[1], a[1], b[1]], lw=0.6, **kw)


def example_pairs(check: Any, limit: int = 6) -> list[int]:
    """Up to ``limit`` disagreeing pairs to draw, spread over the causes: the first pair of
    each cause in :data:`CAUSES` order, then the next of each, and so on."""
    causes = np.asarray(check.cause)
    queues = [list(np.flatnonzero(causes == c)[:limit]) for c in range(len(CAUSES))]
    out: list[int] = []
    while len(out) < limit and any(queues):
        for q in queues:
            if q and len(out) < limit:
                out.append(int(q.pop(0)))
    return out


def workspace(analysis: Analysis, result: AngleResult) -> Figure:
    """The shape with R, the OGP and its grasp line, a few friction cones, and example pairs
    on which the methods disagree (a chord between the two contacts, coloured by cause)."""
    from matplotlib.lines import Line2D

    shape, curve, check = analysis.shape, result.curve, result.check
    theta = math.radians(result.half_angle_deg)
    fig = Figure(figsize=(6.4, 5.4))
    ax = fig.subplots()
    outline = shape.outline()
    ax.fill(outline[:, 0], outline[:, 1], color="#f0f0f0", ec="#333333", lw=1.2, zorder=1)
    c = analysis.contacts
    size = float(np.max(np.ptp(outline, axis=0)))
    length = 0.18 * size
    for k in np.linspace(0, len(c) - 1, min(12, len(c))).astype(int):
        _cone(ax, c.p[k], c.n[k], theta, 0.6 * length, color="#1f77b4", alpha=0.12, ec="none", zorder=2)  # fmt: skip
    handles: list[Any] = [
        _patch("#c6dbef", f"friction cone (half-angle {_deg(result.half_angle_deg)})")
    ]
    shown = example_pairs(check)
    drawn: set[str] = set()
    for k in shown:
        cause = CAUSES[int(check.cause[k])]
        p1, p2 = c.p[check.i[k]], c.p[check.j[k]]
        colour = CAUSE_COLOURS[cause]
        ax.plot([p1[0], p2[0]], [p1[1], p2[1]], "-", color=colour, lw=1.3, zorder=4)
        ax.plot([p1[0]], [p1[1]], "o", color=colour, ms=4, zorder=5)
        ax.plot([p2[0]], [p2[1]], "s", color=colour, ms=4, zorder=5)
        if cause not in drawn:
            drawn.add(cause)
            handles.append(
                Line2D([], [], color=colour, lw=1.3, label=f"disagreeing pair, cause {cause}")
            )
    if shown:
        handles.append(Line2D([], [], marker="o", ls="none", color="0.3", ms=4, label="its base contact (o) and other (square)"))  # fmt: skip
    else:
        handles.append(Line2D([], [], ls="none", label="no disagreeing pair: the methods agree"))
    R, nR = np.asarray(curve.base_point), np.asarray(curve.base_normal)
    _cone(ax, R, nR, theta, length, color="#ff7f0e", alpha=0.35, ec="#ff7f0e", zorder=4)
    ax.plot(*R, "o", color="#ff7f0e", ms=7, zorder=6)
    handles.append(Line2D([], [], marker="o", ls="none", color="#ff7f0e", label="base point R (s = 0 from R)"))  # fmt: skip
    # Labels sit outside the shape, along the outward normal, so an outline never hides them.
    ax.annotate("R", (float(R[0]), float(R[1])), textcoords="offset points", xytext=tuple(-14 * nR), ha="center",
                va="center", fontsize=10, color="#c05000", annotation_clip=False)  # fmt: skip
    if math.isfinite(curve.optimal_s):
        p, n, _ = shape.evaluate(curve.base + curve.optimal_s)
        _cone(ax, p, n, theta, length, color="#2ca02c", alpha=0.35, ec="#2ca02c", zorder=4)
        ax.plot([R[0], p[0]], [R[1], p[1]], "--", color="#2ca02c", lw=1.4, zorder=4)
        ax.plot(*p, "s", color="#2ca02c", ms=7, zorder=6)
        ax.annotate("OGP", (float(p[0]), float(p[1])), textcoords="offset points", xytext=tuple(-16 * np.asarray(n)),
                    ha="center", va="center", fontsize=10, color="#1a7a1a", annotation_clip=False)  # fmt: skip
        handles.append(Line2D([], [], ls="--", color="#2ca02c", label="grasp line R-OGP"))
        handles.append(Line2D([], [], marker="s", ls="none", color="#2ca02c", label=f"OGP (s = {curve.optimal_s:.3f} from R)"))  # fmt: skip
    ax.set_aspect("equal")
    ax.margins(0.12)  # room for the labels outside the outline
    ax.set_xlabel("x [length units]")
    ax.set_ylabel("y [length units]")
    ax.set_title(f"Work space: {shape.name}, half-angle {_deg(result.half_angle_deg)}", fontsize=10)
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, fontsize=7, frameon=False)  # fmt: skip
    ax.grid(True, lw=0.3, alpha=0.5)
    return fig


def dual_space(analysis: Analysis, result: AngleResult) -> Figure:
    """R' with homologous segments (Fig. 3 style) and the OGP's standardised segments
    with L0, Lp1, Lp2 (Figs. 5-6 style)."""
    shape, curve = analysis.shape, result.curve
    theta = math.radians(result.half_angle_deg)
    y_r = analysis.base_height
    fig = Figure(figsize=(11.0, 4.8))
    ax1, ax2 = fig.subplots(1, 2)
    half = _homologous_panel(ax1, shape, curve, theta, y_r)
    _ogp_panel(ax2, shape, curve, theta, y_r, half)
    return fig


def _homologous_panel(ax: Any, shape: Any, curve: Any, theta: float, y_r: float) -> float:
    """(a) homologous segments of contacts spread along the contour, in R's frame.

    Returns the half-width of R' (``b0 tan(theta)``, ``b0 = 1 / y_R``).
    """
    per = shape.perimeter
    s_other = curve.base + (np.arange(1, 25) / 25.0) * per
    p_other, n_other, _ = shape.evaluate(s_other)
    m = len(s_other)
    R = np.tile(curve.base_point, (m, 1))
    nR = np.tile(curve.base_normal, (m, 1))
    res = dual.dual_test(R, nR, p_other, n_other, theta, y_r)
    b0 = 1.0 / y_r
    half = b0 * math.tan(theta)
    # A translated pair lives in its own dual frame (R' at b0' = 1/(y_R + t)); scaling that
    # frame by b0 / b0' lays its R' onto the untranslated one and keeps the intersection.
    moved = res.decided & (res.translation != 0.0)
    for k in np.flatnonzero(res.decided):
        seg = res.other_segment[k] * (b0 / res.b0[k])
        colour = _OK if res.verdict[k] else _NO
        ax.plot(
            seg[:, 0],
            seg[:, 1],
            "--" if moved[k] else "-",
            color=colour,
            lw=1.2 if res.verdict[k] else 0.8,
        )
    ax.plot([-half, half], [b0, b0], "-", color="#ff7f0e", lw=3.0, label="R'")
    ax.plot([], [], "-", color=_OK, label="P' meets R' (graspable)")
    ax.plot([], [], "-", color=_NO, label="P' misses R'")
    if moved.any():
        ax.plot([], [], "--", color="0.3", label="after a translation (rescaled)")
    span = max(4.0 * half, 0.5 * b0)
    ax.set_xlim(-span, span)
    ax.set_ylim(b0 - 1.5 * span, b0 + 1.5 * span)
    ax.axhline(0.0, color="0.6", lw=0.5)
    ax.axvline(0.0, color="0.6", lw=0.5)
    ax.set_title(
        f"Dual space: R' and the segments of {m} homologous points (y_R = {y_r:g})", fontsize=9
    )
    ax.set_xlabel("a [1 / length units]")
    ax.set_ylabel("b [1 / length units]")
    ax.legend(loc="upper right", fontsize=7)
    return half


def _ogp_panel(ax: Any, shape: Any, curve: Any, theta: float, y_r: float, half: float) -> None:
    """(b) the OGP's standardised segments on the line b = b0."""
    ax.set_title("Standardised segments at the OGP (Proposition 1, eqs. (5)-(7))", fontsize=9)
    ax.set_xlabel("u: a-coordinate on the line b = b0 [1 / length units]")
    ax.set_yticks([])
    if not math.isfinite(curve.optimal_s):
        ax.text(0.5, 0.5, "no point has GSI > 0", ha="center", transform=ax.transAxes)
        return
    p, n, _ = shape.evaluate(curve.base + curve.optimal_s)
    g = gsi.gsi_pairs(
        np.asarray(curve.base_point)[None],
        np.asarray(curve.base_normal)[None],
        p[None],
        n[None],
        theta,
        y_r,
    )
    st = g.standardised
    lo2, hi2 = sorted((float(st.alpha[0]), float(st.delta[0])))
    pu = float(st.p[0])
    _standardised_segments(ax, g, half, lo2, hi2, pu)
    _distance_arrows(ax, g, half, lo2, hi2, pu)
    for x, label in (
        (lo2, "\N{GREEK SMALL LETTER ALPHA}"),
        (hi2, "\N{GREEK SMALL LETTER DELTA}"),
    ):
        ax.text(x, 0.08, label, ha="center", fontsize=10)
    width = max(hi2, half) - min(lo2, -half)
    ax.set_xlim(min(lo2, -half) - 0.1 * width, max(hi2, half) + 0.1 * width)
    ax.set_ylim(-0.6, 2.3)
    ax.legend(loc="upper center", fontsize=7, ncol=2)
    ax.text(0.02, 0.02, f"GSI = {float(g.gsi[0]):.4f}", transform=ax.transAxes, fontsize=9)


def _standardised_segments(ax: Any, g: Any, half: float, lo2: float, hi2: float, pu: float) -> None:
    """L1 = R', L2 = the standardised P', their overlap L0, and the image p of line R-OGP."""
    ax.plot([-half, half], [1.0, 1.0], "-", color="#ff7f0e", lw=4, label=f"L1 = R' ({g.L1[0]:.4g})")
    ax.plot(
        [lo2, hi2],
        [0.0, 0.0],
        "-",
        color="#1f77b4",
        lw=4,
        label=f"L2 = standardised P' ({g.L2[0]:.4g})",
    )
    o_lo, o_hi = max(-half, lo2), min(half, hi2)
    ax.plot(
        [o_lo, o_hi],
        [0.5, 0.5],
        "-",
        color="#2ca02c",
        lw=4,
        label=f"L0 = overlap ({g.L0[0]:.4g})",
    )
    ax.axvline(pu, color="#d62728", lw=1.2, ls="--", label=f"p = image of line R-OGP ({pu:.4g})")


def _distance_arrows(ax: Any, g: Any, half: float, lo2: float, hi2: float, pu: float) -> None:
    """Lp1 and Lp2: from p to the nearer end of L1 (above) and of L2 (below)."""
    near1 = -half if pu - (-half) <= half - pu else half
    near2 = lo2 if pu - lo2 <= hi2 - pu else hi2
    ax.annotate(
        "",
        xy=(near1, 1.15),
        xytext=(pu, 1.15),
        arrowprops={"arrowstyle": "<->", "color": "#ff7f0e"},
    )
    ax.text(
        0.5 * (near1 + pu),
        1.22,
        f"Lp1 = {g.Lp1[0]:.4g}",
        ha="center",
        fontsize=8,
        color="#c05000",
    )
    ax.annotate(
        "",
        xy=(near2, -0.15),
        xytext=(pu, -0.15),
        arrowprops={"arrowstyle": "<->", "color": "#1f77b4"},
    )
    ax.text(
        0.5 * (near2 + pu),
        -0.3,
        f"Lp2 = {g.Lp2[0]:.4g}",
        ha="center",
        fontsize=8,
        color="#14507a",
    )


def feasibility(analysis: Analysis, result: AngleResult) -> Figure:
    """The reference oracle's force-closure map over (s1, s2), and per other method a
    difference map against it: where the method says yes and the reference no (up
    triangles), no where the reference says yes (down triangles), or gives no verdict
    (crosses), coloured by the disagreement's cause. Both axes are CCW distances from R, the
    frame of the GSI curves; dotted lines are the shape's corners."""
    from matplotlib.colors import ListedColormap

    check = result.check
    per = analysis.shape.perimeter
    n = analysis.samples
    ref_name = check.reference_method()
    others = [m for m in check.methods if m != ref_name]
    rel, rank = _from_r(analysis)
    x, y = rel[check.i], rel[check.j]
    ref = check.methods[ref_name].verdict
    panels = 1 + len(others)
    cols = min(3, panels)
    rows = math.ceil(panels / cols)
    fig = Figure(figsize=(3.7 * cols, 3.6 * rows + 0.9))
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    corners = result.curve.corners

    def grid_of(values: np.ndarray, fill: int) -> np.ndarray:
        g = np.full((n, n), fill, dtype=np.int8)  # the diagonal is no pair: drawn as "not"
        g[rank[check.i], rank[check.j]] = values
        return g

    # Reference: 0 undecided, 1 not, 2 closure.
    ax = axes[0]
    ax.imshow(grid_of(np.clip(ref, -1, 1) + 1, 1).T, origin="lower", extent=(0, per, 0, per),
              cmap=ListedColormap(["#fde0dd", "#f7f7f7", "#238b45"]), vmin=0, vmax=2,
              interpolation="nearest")  # fmt: skip
    closure = int(np.count_nonzero(ref == 1))
    ax.set_title(
        f"reference: {ref_name}\n{closure} of {check.pairs} pairs force closure", fontsize=8
    )
    causes = np.asarray(check.cause)
    present: set[str] = set()
    for ax, name in zip(axes[1:], others, strict=False):
        v = check.methods[name].verdict
        # Background: where both agree, closure (grey) or not (white).
        agree = np.where((v == ref) & (ref == 1), 1, 0).astype(np.int8)
        ax.imshow(grid_of(agree, 0).T, origin="lower", extent=(0, per, 0, per),
                  cmap=ListedColormap(["#ffffff", "#d9d9d9"]), vmin=0, vmax=1,
                  interpolation="nearest")  # fmt: skip
        differ = v != ref
        yes = differ & (v == 1) & (ref == 0)
        no = differ & (v == 0) & (ref == 1)
        undecided = differ & ~yes & ~no
        for mask, marker in ((yes, "^"), (no, "v"), (undecided, "x")):
            for c, cause in enumerate(CAUSES):
                k = mask & (causes == c)
                if np.any(k):
                    present.add(cause)
                    ax.plot(x[k], y[k], marker, ms=2.4, mew=0.6, color=CAUSE_COLOURS[cause],
                            alpha=0.9, rasterized=True, ls="none")  # fmt: skip
        ax.set_title(
            f"{name} vs {ref_name}: {int(np.count_nonzero(differ))} differ\n"
            f"{int(np.count_nonzero(yes))} yes/no, {int(np.count_nonzero(no))} no/yes, "
            f"{int(np.count_nonzero(undecided))} undecided",
            fontsize=8,
        )
    for ax in axes[:panels]:
        _corner_lines(ax, corners, both=True)
        ax.set_xlim(0, per)
        ax.set_ylim(0, per)
        ax.set_xlabel("s1: base contact, CCW from R", fontsize=7)
        ax.set_ylabel("s2: other contact, CCW from R", fontsize=7)
        ax.tick_params(labelsize=7)
    for ax in axes[panels:]:
        ax.set_visible(False)
    fig.legend(handles=_feasibility_handles(ref_name, present), loc="lower center", ncol=4, fontsize=7, frameon=False)  # fmt: skip
    fig.suptitle(
        f"Feasibility: {analysis.shape.name}, half-angle {_deg(result.half_angle_deg)}, "
        f"mode {check.mode}, N = {n}",
        fontsize=10,
    )
    fig.subplots_adjust(bottom=0.1 + 0.12 / rows, hspace=0.45, wspace=0.35)
    return fig


def _feasibility_handles(ref_name: str, present: set[str]) -> list[Any]:
    """The feasibility figure's legend: the reference's colours, the agreement's, the
    markers of a disagreement and the colours of the causes present."""
    from matplotlib.lines import Line2D

    handles = [
        _patch("#238b45", f"{ref_name}: force closure"),
        _patch("#f7f7f7", f"{ref_name}: not"),
        _patch("#d9d9d9", "both agree: force closure"),
        _patch("#ffffff", "both agree: not"),
        Line2D([], [], marker="^", ls="none", color="0.2", label=f"method yes, {ref_name} no"),
        Line2D([], [], marker="v", ls="none", color="0.2", label=f"method no, {ref_name} yes"),
        Line2D([], [], marker="x", ls="none", color="0.2", label="one of them undecided"),
        Line2D([], [], ls=":", color="0.45", label="corner of the shape"),
    ]
    handles += [_patch(CAUSE_COLOURS[c], f"cause: {c}") for c in CAUSES if c in present]
    if not present:
        handles.append(_patch("#ffffff", "no disagreement: every method agrees"))
    return handles


def _line_proxy(style: str, colour: str, label: str) -> Any:
    from matplotlib.lines import Line2D

    return Line2D([], [], ls=style, color=colour, label=label)


def _patch(colour: str, label: str) -> Any:
    from matplotlib.patches import Patch

    return Patch(facecolor=colour, edgecolor="#555555", lw=0.4, label=label)


def sections(analysis: Analysis) -> Figure:
    """Graspable and GSI > 0 sections along the contour from the base point, per angle."""
    per = analysis.shape.perimeter
    k = len(analysis.angles)
    fig = Figure(figsize=(8.0, 0.9 + 0.55 * k))
    ax = fig.subplots()
    for row, res in enumerate(analysis.angles):
        y = k - 1 - row
        curve = res.curve
        for (a, b), degenerate in zip(
            curve.graspable_sections, curve.degenerate_sections(), strict=True
        ):
            ax.barh(
                y,
                b - a,
                left=a,
                height=0.55,
                color="#9ecae1" if degenerate else "#3182bd",
                ec="#08519c",
                lw=0.5,
            )
        for a, b in curve.gsi_sections:
            ax.barh(y, b - a, left=a, height=0.2, color="#fd8d3c")
        if math.isfinite(curve.optimal_s):
            ax.plot([curve.optimal_s], [y], "k|", ms=14, mew=2)
    for c in analysis.angles[0].curve.corners:
        ax.axvline(c, color="0.5", lw=0.6, ls=":")
    ax.set_yticks(range(k))
    ax.set_yticklabels([_deg(r.half_angle_deg) for r in reversed(analysis.angles)])
    ax.set_xlim(0, per)
    ax.set_xlabel("CCW distance from the base point R [length units]")
    ax.set_ylabel("half-angle")
    from matplotlib.lines import Line2D

    ax.legend(
        handles=[
            _patch("#3182bd", "graspable section"),
            _patch("#9ecae1", "graspable, GSI degenerate (0 throughout)"),
            _patch("#fd8d3c", "GSI > 0"),
            Line2D([], [], marker="|", ls="none", color="k", ms=10, mew=2, label="OGP"),
            Line2D([], [], ls=":", color="0.5", label="corner"),
        ],
        loc="upper center", bbox_to_anchor=(0.5, -0.35 - 0.1 / k), ncol=5, fontsize=7, frameon=False,
    )  # fmt: skip
    ax.set_title(f"Graspable sections along the contour from R: {analysis.shape.name}", fontsize=9)
    return fig


def gsi_curves(analysis: Analysis, paper: dict[str, Any] | None = None) -> Figure:
    """The GSI curves of every angle (Fig. 8 style), corners and OGPs marked."""
    fig = Figure(figsize=(7.6, 4.4))
    ax = fig.subplots()
    for res in analysis.angles:
        res.curve.plot(ax=ax)
    if paper:
        for deg, vals in paper.get("angles", {}).items():
            if any(abs(r.half_angle_deg - deg) < 1e-9 for r in analysis.angles):
                ax.plot([vals["ogp"]], [vals["gsi"]], "kx", ms=8, mew=1.5)
                ax.annotate(
                    f"paper {_deg(deg)}: {vals['ogp']:.2f}, {vals['gsi']:.4f}",
                    (vals["ogp"], vals["gsi"]), textcoords="offset points", xytext=(6, -12), fontsize=7,
                )  # fmt: skip
        ax.plot([], [], "kx", label="the paper's OGP")
    ax.plot([], [], "o", color="0.3", ms=4, label="our OGP (largest GSI)")
    ax.fill_between(
        [], [], color="0.3", alpha=0.12, lw=0, label="graspable section (angle's colour)"
    )
    ax.fill_between(
        [], [], color="0.3", alpha=0.05, lw=0, label="graspable, GSI degenerate (paler)"
    )
    ax.plot([], [], ":", color="0.6", lw=0.8, label="corner of the shape")
    ax.set_xlabel("CCW distance from the base point R [length units]")
    ax.set_ylabel("GSI (dimensionless)")
    ax.set_title(f"Grasp Stability Index along the contour: {analysis.shape.name}")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3, frameon=False)
    ax.grid(True, lw=0.3, alpha=0.5)
    return fig


def metrics_scatter(analysis: Analysis, result: AngleResult) -> Figure:
    """GSI against the Ferrari-Canny epsilon and the angular margin, over all pairs."""
    check = result.check
    g = result.pair_gsi
    closure = check.margin_rad > 0
    show = closure | (g > 0)
    fig = Figure(figsize=(10.0, 4.2))
    ax1, ax2 = fig.subplots(1, 2)
    corr = result.correlations
    for ax, values, label, key in (
        (ax1, check.epsilon, "Ferrari-Canny epsilon (L1) [dimensionless]", "epsilon"),
        (ax2, check.margin_rad, "angular margin [rad]", "margin"),
    ):
        k1 = show & closure
        k2 = show & ~closure
        ax.plot(
            g[k1],
            values[k1],
            ".",
            ms=2,
            alpha=0.5,
            color="#1f77b4",
            rasterized=True,
            label="force-closure pairs",
        )
        if np.any(k2):
            ax.plot(
                g[k2],
                values[k2],
                ".",
                ms=2,
                alpha=0.6,
                color="#d62728",
                rasterized=True,
                label="GSI > 0, not force closure",
            )
        rho = corr.get(key)
        ax.set_title(
            f"Spearman rho = {rho:.3f} over {corr['pairs']} force-closure pairs" if rho is not None
            else "Spearman rho undefined (too few force-closure pairs)",
            fontsize=9,
        )  # fmt: skip
        ax.set_xlabel("GSI (dimensionless)")
        ax.set_ylabel(label)
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.legend(fontsize=7, markerscale=4)
    fig.suptitle(
        f"Does the GSI rank grasps like the classical measures? {analysis.shape.name}, "
        f"half-angle {_deg(result.half_angle_deg)}",
        fontsize=10,
    )
    return fig


def audited_method(analysis: Analysis, result: AngleResult, name: str) -> Figure:
    """An audited (external) method: its verdict map against the closed form, and example
    disagreements drawn in the work space."""
    check = result.check
    diag = check.diagnosis[name]
    n = analysis.samples
    per = analysis.shape.perimeter
    fig = Figure(figsize=(11.0, 4.8))
    ax1, ax2 = fig.subplots(1, 2)
    _, rank = _from_r(analysis)
    mine = check.methods[name].verdict
    ref = (
        check.methods["closed_form"].verdict
        if "closed_form" in check.methods
        else (check.margin_rad > 0).astype(np.int8)
    )
    # 0 agree no, 1 agree yes, 2 extra (method yes, reference no), 3 missing, 4 undecided
    code = np.where(mine < 0, 4, np.where(mine == ref, mine, np.where(mine == 1, 2, 3)))
    grid = np.zeros((n, n), dtype=np.int8)
    grid[rank[check.i], rank[check.j]] = code
    np.fill_diagonal(grid, 0)
    from matplotlib.colors import ListedColormap

    cmap = ListedColormap(["#f7f7f7", "#238b45", "#d62728", "#1f77b4", "#9467bd"])
    ax1.imshow(
        grid.T,
        origin="lower",
        extent=(0, per, 0, per),
        cmap=cmap,
        vmin=0,
        vmax=4,
        interpolation="nearest",
    )
    _corner_lines(ax1, result.curve.corners, both=True)
    ax1.set_xlabel("s1: base contact, CCW from R [length units]", fontsize=8)
    ax1.set_ylabel("s2: other contact, CCW from R [length units]", fontsize=8)
    ax1.set_title(f"{name} against the closed form", fontsize=9)
    ax1.legend(
        handles=[
            _patch("#238b45", "both: force closure"),
            _patch("#f7f7f7", "both: not"),
            _patch("#d62728", f"{name} says yes, wrongly"),
            _patch("#1f77b4", f"{name} misses it"),
            _patch("#9467bd", "undecided (raised)"),
            _line_proxy(":", "0.45", "corner of the shape"),
        ],
        fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, frameon=False,
    )  # fmt: skip
    diag.plot_examples(analysis.shape, ax=ax2)
    ax2.set_xlabel("x [length units]")
    ax2.set_ylabel("y [length units]")
    pattern = diag.pattern or "no disagreement"
    ax2.set_title(f"Examples in the work space; diagnosis: {pattern}", fontsize=9)
    fig.suptitle(
        f"Audited method {name}: {analysis.shape.name}, half-angle {_deg(result.half_angle_deg)}",
        fontsize=10,
    )
    return fig
