"""Reports on parallel-jaw grasps on meshes: one object, or an audited object set.

Per object: a rendered view of the mesh with the best grasp by each measure (planar GSI, 3-D
soft-contact line margin), the closing-plane section of one grasp beside its dual-space
picture, and the agreement table (closures per method, disagreements by cause) at each
friction angle. For a set: the share of grasps where the planar analysis and 3-D force
closure disagree, by cause, against the friction angle. Figures are drawn with matplotlib's
Agg backend (no window); the directory is written atomically
(:func:`dualgrasp.report.writer.atomic_directory`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp.mesh.analysis import HARD_SENTENCE, AngleDecision, GraspGeometry
from dualgrasp.mesh.causes import MESH_CAUSE_COLOURS, MESH_CAUSES, planar_vs_3d
from dualgrasp.report.escape import html_escape, md_escape
from dualgrasp.report.writer import atomic_directory, write_documents

__all__ = ["object_summary", "set_summary", "write_object_report", "write_set_report", "best_grasps"]

# Faces drawn in the 3-D view at most (matplotlib's 3-D is slow; a subsample reads the same).
_MAX_DRAWN_FACES = 4000


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def best_grasps(d: AngleDecision) -> dict[str, int]:
    """The best grasp by each measure: ``gsi`` (planar) and ``margin_3d`` (3-D line margin)."""
    out: dict[str, int] = {}
    if np.any(d.gsi > 0):
        out["gsi"] = int(np.argmax(d.gsi))
    m = np.where(np.isfinite(d.margin3d), d.margin3d, -np.inf)
    if np.any(np.isfinite(m)):
        out["margin_3d"] = int(np.argmax(m))
    return out


def object_summary(geom: GraspGeometry, decisions: Sequence[AngleDecision]) -> dict[str, Any]:
    """The numbers of one object's report."""
    reasons: dict[str, int] = {}
    for s in geom.sections:
        if s is not None and not s.usable:
            reasons[str(s.reason)] = reasons.get(str(s.reason), 0) + 1
    return {
        "mesh": geom.mesh.info(),
        "grasps": len(geom),
        "normals": geom.contacts.normals,
        "unusable_sections": reasons,
        "angles": [
            {**d.summary(), "best": {k: {"grasp": v, "gsi": float(d.gsi[v]), "margin_3d_rad": float(d.margin3d[v])} for k, v in best_grasps(d).items()}}  # fmt: skip
            for d in decisions
        ],
        "hard_3d": HARD_SENTENCE,
    }


def figure_mesh_view(path: Path, geom: GraspGeometry, d: AngleDecision) -> None:
    """The mesh with the best grasps drawn as jaw lines (matplotlib 3-D)."""
    plt = _plt()
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    tm = geom.mesh.mesh
    tri = tm.triangles
    if len(tri) > _MAX_DRAWN_FACES:
        tri = tri[np.random.default_rng(0).choice(len(tri), _MAX_DRAWN_FACES, replace=False)]
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    ax.add_collection3d(Poly3DCollection(tri, facecolor="#c8d3e0", edgecolor="#8899aa", linewidth=0.1, alpha=0.35))  # fmt: skip
    colours = {"gsi": "#d62728", "margin_3d": "#2ca02c"}
    c = geom.contacts
    for name, k in best_grasps(d).items():
        seg = np.stack([c.p1[k], c.p2[k]])
        ax.plot(*seg.T, color=colours[name], linewidth=2.5, label=f"best {name.replace('_', ' ')} (grasp {k})")  # fmt: skip
        ax.scatter(*seg.T, color=colours[name], s=30)
    lo, hi = tm.bounds
    mid, r = 0.5 * (lo + hi), 0.5 * float(np.max(hi - lo))
    ax.set_xlim(mid[0] - r, mid[0] + r)
    ax.set_ylim(mid[1] - r, mid[1] + r)
    ax.set_zlim(mid[2] - r, mid[2] + r)
    ax.set_title(f"{geom.mesh.name}: best grasps at {d.half_angle_deg:.3g} deg")
    ax.legend(loc="upper left", fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure_section_dual(path: Path, geom: GraspGeometry, k: int, half_angle_deg: float) -> None:
    """Grasp ``k``'s closing-plane section (contacts, normals, cones) and its dual picture."""
    from dualgrasp.dual.construction import dual_test

    plt = _plt()
    sec = geom.sections[k]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.5))
    th = math.radians(half_angle_deg)
    if sec is not None:
        for lp in sec.loops:
            a1.plot(lp[:, 0], lp[:, 1], color="#999999", linewidth=0.8)
    if sec is not None and sec.usable and sec.shape is not None:
        o = sec.shape.outline()
        o = np.vstack([o, o[:1]])
        a1.plot(o[:, 0], o[:, 1], color="#1f77b4", linewidth=1.5, label="contour of the contacts")
        size = 0.15 * float(np.max(np.ptp(o, axis=0)))
        for p, n, lab in ((sec.p1, sec.n1, "jaw 1"), (sec.p2, sec.n2, "jaw 2")):
            a1.scatter(*p, color="#d62728", zorder=3)
            a1.annotate(lab, p, textcoords="offset points", xytext=(4, 4), fontsize=8)
            for sgn in (-1.0, 1.0):
                c, s = math.cos(sgn * th), math.sin(sgn * th)
                e = np.array([c * n[0] - s * n[1], s * n[0] + c * n[1]])
                a1.plot(*np.stack([p, p + size * e]).T, color="#ff7f0e", linewidth=1)
        a1.plot(*np.stack([sec.p1, sec.p2]).T, color="#2ca02c", linestyle="--", linewidth=1, label="closing axis")  # fmt: skip
        r = dual_test(sec.p1[None], sec.n1[None], sec.p2[None], sec.n2[None], th, detail=True)
        bs, os_ = r.base_segment[0], r.other_segment[0]
        a2.plot(bs[:, 0], bs[:, 1], color="#1f77b4", linewidth=2, label="R' (jaw 1's cone)")
        if np.all(np.isfinite(os_)):
            a2.plot(os_[:, 0], os_[:, 1], color="#ff7f0e", linewidth=2, label="P' (jaw 2's cone)")
        if np.all(np.isfinite(r.point[0])):
            a2.scatter(*r.point[0], color="#d62728", zorder=3, label="image of line RP")
        a2.set_title(f"dual space: {'graspable' if r.verdict[0] else 'not graspable'} (Fact 1)")
        a2.legend(fontsize=8)
    else:
        reason = "no section" if sec is None else f"section unusable: {sec.reason}"
        a2.text(0.5, 0.5, reason, ha="center", va="center", transform=a2.transAxes)
    a1.set_aspect("equal")
    a1.set_title(f"closing-plane section, grasp {k}")
    a1.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _agreement_rows(angles: list[dict[str, Any]]) -> tuple[list[str], list[list[str]]]:
    methods = list(angles[0]["closure"]) if angles else []
    head = ["half-angle", "mu", "grasps", *[f"closure: {m}" for m in methods], "disagree", "causes", "unexplained"]  # fmt: skip
    rows = []
    for a in angles:
        causes = ", ".join(f"{k} {v}" for k, v in a["causes"].items() if v) or "none"
        rows.append([f"{a['half_angle_deg']:.4g}", f"{a['mu']:.3g}", str(a["grasps"]), *[str(a["closure"][m]) for m in methods], str(a["disagreements"]), causes, str(a["unexplained"])])  # fmt: skip
    return head, rows


def _md_table(head: list[str], rows: list[list[str]]) -> str:
    out = ["| " + " | ".join(md_escape(h) for h in head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(md_escape(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def _html_table(head: list[str], rows: list[list[str]]) -> str:
    th = "".join(f"<th>{html_escape(h)}</th>" for h in head)
    trs = "".join("<tr>" + "".join(f"<td>{html_escape(c)}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{th}</tr>{trs}</table>\n"


def _documents(title: str, blocks: list[tuple[str, Any]]) -> tuple[str, str]:
    """Markdown and HTML from blocks ("h2", text) / ("p", text) / ("table", (head, rows)) / ("img", (file, alt))."""
    md, html = [f"# {md_escape(title)}\n"], [f"<!doctype html><meta charset='utf-8'><title>{html_escape(title)}</title><h1>{html_escape(title)}</h1>\n"]  # fmt: skip
    for kind, value in blocks:
        if kind == "h2":
            md.append(f"\n## {md_escape(value)}\n")
            html.append(f"<h2>{html_escape(value)}</h2>\n")
        elif kind == "p":
            md.append(f"\n{md_escape(value)}\n")
            html.append(f"<p>{html_escape(value)}</p>\n")
        elif kind == "table":
            md.append("\n" + _md_table(*value))
            html.append(_html_table(*value))
        elif kind == "img":
            md.append(f"\n![{md_escape(value[1])}]({value[0]})\n")
            html.append(f"<p><img src='{html_escape(value[0])}' alt='{html_escape(value[1])}' style='max-width:100%'></p>\n")  # fmt: skip
    return "".join(md), "".join(html)


def _object_blocks(summary: dict[str, Any], figs: dict[str, str]) -> list[tuple[str, Any]]:
    m = summary["mesh"]
    blocks: list[tuple[str, Any]] = [
        ("h2", f"object {m['name']}"),
        ("p", f"{m['faces']} faces, {'watertight' if m['watertight'] else 'NOT watertight'}, volume {m['volume']:.4g}, "
              f"{m['degenerate_faces_dropped']} degenerate faces dropped; {'; '.join(m['notes'])}. "
              f"{summary['grasps']} grasps, {summary['normals']} normals; unusable sections: "
              f"{', '.join(f'{k} {v}' for k, v in summary['unusable_sections'].items()) or 'none'}."),  # fmt: skip
        ("table", _agreement_rows(summary["angles"])),
        ("p", "3-D with hard contacts: " + summary["hard_3d"] + "."),
    ]
    if "view" in figs:
        blocks.append(("img", (figs["view"], "the mesh with the best grasp by each measure")))
    if "section" in figs:
        blocks.append(("img", (figs["section"], "closing-plane section and the dual-space picture of one grasp")))  # fmt: skip
    return blocks


def write_object_report(out: str | Path, geom: GraspGeometry, decisions: Sequence[AngleDecision], *, force: bool = False) -> dict[str, Any]:  # fmt: skip
    """One object's report directory (summary.json, report.md, index.html, figures/)."""
    summary = object_summary(geom, decisions)
    with atomic_directory(out, force=force) as tmp:
        figs = _object_figures(Path(tmp), geom, decisions[0], "")
        md, html = _documents(f"dualgrasp mesh report: {geom.mesh.name}", _object_blocks(summary, figs))  # fmt: skip
        write_documents(Path(tmp), summary, md, html)
    return summary


def _object_figures(tmp: Path, geom: GraspGeometry, d: AngleDecision, prefix: str) -> dict[str, str]:  # fmt: skip
    (tmp / "figures").mkdir(exist_ok=True)
    view = f"figures/{prefix}mesh-view.png"
    figure_mesh_view(tmp / view, geom, d)
    figs = {"view": view}
    best = best_grasps(d)
    k = best.get("gsi", best.get("margin_3d", 0))
    sec = f"figures/{prefix}section-dual.png"
    figure_section_dual(tmp / sec, geom, k, d.half_angle_deg)
    figs["section"] = sec
    return figs


def set_summary(records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Totals over an audit's records: per angle, grasps and disagreements by cause."""
    by_angle: dict[float, dict[str, Any]] = {}
    errors = []
    objects = set()
    for r in records:
        if "error" in r:
            errors.append({"object": r["object"], "error": r["error"]})
            continue
        objects.add(r["object_key"])
        s = r["summary"]
        a = by_angle.setdefault(r["half_angle_deg"], {"half_angle_deg": r["half_angle_deg"], "mu": s["mu"], "objects": 0, "grasps": 0, "disagreements": 0, "causes": dict.fromkeys(MESH_CAUSES, 0), "planar_vs_3d": dict.fromkeys(MESH_CAUSES, 0), "closure": {}})  # fmt: skip
        a["objects"] += 1
        a["grasps"] += s["grasps"]
        a["disagreements"] += s["disagreements"]
        for k, v in s["causes"].items():
            a["causes"][k] = a["causes"].get(k, 0) + v
        v3 = r["verdicts"].get("socp_3d", r["verdicts"]["closed_form_3d"])
        pv = planar_vs_3d(np.array(r["verdicts"]["dual"], np.int8), np.array(v3, np.int8), np.array(r["cause"], np.int8))  # fmt: skip
        for k, v in pv.items():
            a["planar_vs_3d"][k] += v
        for k, v in s["closure"].items():
            a["closure"][k] = a["closure"].get(k, 0) + v
    angles = []
    for deg in sorted(by_angle):
        a = by_angle[deg]
        a["unexplained"] = a["causes"]["unexplained"]
        a["share"] = {k: (v / a["grasps"] if a["grasps"] else 0.0) for k, v in a["planar_vs_3d"].items()}
        a["planar_vs_3d_total"] = sum(a["planar_vs_3d"].values())
        a["share_disagree"] = a["planar_vs_3d_total"] / a["grasps"] if a["grasps"] else 0.0
        a["share_any"] = a["disagreements"] / a["grasps"] if a["grasps"] else 0.0
        angles.append(a)
    return {"objects": len(objects), "errors": errors, "angles": angles, "causes": list(MESH_CAUSES), "hard_3d": HARD_SENTENCE}  # fmt: skip


def figure_set_causes(path: Path, summary: dict[str, Any]) -> None:
    """Share of grasps where planar and 3-D disagree, stacked by cause, against the half-angle."""
    plt = _plt()
    angles = summary["angles"]
    x = np.arange(len(angles))
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    bottom = np.zeros(len(angles))
    for cause in MESH_CAUSES:
        h = np.array([100.0 * a["share"][cause] for a in angles])
        if np.any(h > 0):
            ax.bar(x, h, bottom=bottom, color=MESH_CAUSE_COLOURS[cause], label=cause, width=0.6)
            bottom += h
    ax.set_xticks(x, [f"{a['half_angle_deg']:.3g} deg\n(mu {a['mu']:.2g})" for a in angles])
    ax.set_ylabel("grasps: planar (dual test) differs from 3-D (SOCP), %")
    ax.set_xlabel("friction-cone half-angle")
    ax.set_title(f"planar (closing-plane) vs 3-D force closure, {summary['objects']} objects")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _set_rows(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Planar (dual test) vs exact 3-D (soft SOCP): disagreements by cause, share of grasps."""
    causes = [c for c in MESH_CAUSES if any(a["planar_vs_3d"][c] for a in summary["angles"]) or c == "unexplained"]  # fmt: skip
    head = ["half-angle", "mu", "objects", "grasps", "planar vs 3-D", *causes, "any two methods", "unexplained (any)"]  # fmt: skip
    rows = [
        [f"{a['half_angle_deg']:.4g}", f"{a['mu']:.3g}", str(a["objects"]), str(a["grasps"]),
         f"{a['planar_vs_3d_total']} ({100 * a['share_disagree']:.1f}%)",
         *[f"{a['planar_vs_3d'][c]} ({100 * a['share'][c]:.1f}%)" for c in causes],
         f"{a['disagreements']} ({100 * a['share_any']:.1f}%): " + ", ".join(f"{k} {v}" for k, v in a["causes"].items() if v),
         str(a["unexplained"])]
        for a in summary["angles"]
    ]  # fmt: skip
    return head, rows


def write_set_report(out: str | Path, records: Sequence[dict[str, Any]], *, detail_objects: int = 2, force: bool = False) -> dict[str, Any]:  # fmt: skip
    """A set's report: the causes against the angle, and the first objects in detail
    (re-analysed from the grasps their records hold)."""
    from dualgrasp.mesh.analysis import decide, grasp_geometry
    from dualgrasp.mesh.jaw import JawGrasps
    from dualgrasp.mesh.load import load_mesh

    summary = set_summary(records)
    good = [r for r in records if "error" not in r]
    with atomic_directory(out, force=force) as tmp:
        tmp = Path(tmp)
        (tmp / "figures").mkdir()
        figure_set_causes(tmp / "figures/causes-by-angle.png", summary)
        blocks: list[tuple[str, Any]] = [
            ("p", f"{summary['objects']} objects; {len(summary['errors'])} could not be read. "
                  "Planar vs 3-D: grasps where the paper's dual-space test on the closing-plane section "
                  "and the exact 3-D soft-contact SOCP both decide and differ, by cause. 'Any two methods' "
                  "also counts the 3-D oracles' own disagreements (the 8-pyramid LP against the SOCP: "
                  "linearisation); every disagreement has one cause. 3-D with hard contacts: " + HARD_SENTENCE + "."),  # fmt: skip
            ("table", _set_rows(summary)),
            ("img", ("figures/causes-by-angle.png", "share of planar-vs-3-D disagreement by cause against the friction angle")),  # fmt: skip
        ]
        for e in summary["errors"]:
            blocks.append(("p", f"not read: {e['object']}: {e['error']}"))
        shown: list[str] = []
        for r in good:
            if r["object_key"] in shown or len(shown) >= detail_objects:
                continue
            shown.append(r["object_key"])
            mesh = load_mesh(r["object"])
            g = r["grasps"]
            grasps = JawGrasps.build([x["point"] for x in g], [x["axis"] for x in g], [x["plane_normal"] for x in g])  # fmt: skip
            geom = grasp_geometry(mesh, grasps, normals=r.get("normals", "face"))
            decs = [decide(geom, q["half_angle_deg"]) for q in good if q["object_key"] == r["object_key"]]
            osum = object_summary(geom, decs)
            figs = _object_figures(tmp, geom, decs[0], f"{r['object_key']}-")
            blocks += _object_blocks(osum, figs)
        md, html = _documents("dualgrasp mesh audit: planar vs 3-D force closure", blocks)
        write_documents(tmp, summary, md, html)
    return summary
