"""Reports on parallel-jaw grasps on meshes: one object, or an audited object set.

Per object: a rendered view of the mesh with the best grasp by each measure (planar GSI, 3-D
soft-contact line margin), the closing-plane section of one grasp beside its dual-space
picture, and the agreement table (closures per method, disagreements by cause) at each
friction angle. For a set: the share of grasps where the planar analysis and 3-D force
closure disagree, by cause, against the friction angle. Figures are matplotlib Figures (no pyplot, no window) written as SVG and
PNG (:func:`dualgrasp.report.figures.save`); the pages keep the contract every report keeps
(:func:`dualgrasp.report.document.document`: findings first, how to read, captions,
glossary, provenance); the directory is written atomically
(:func:`dualgrasp.report.writer.atomic_directory`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp._files import file_digest
from dualgrasp.causes import texts_of
from dualgrasp.dual.construction import dual_test
from dualgrasp.mesh.analysis import (
    HARD_SENTENCE,
    AngleDecision,
    GraspGeometry,
    decide,
    grasp_geometry,
)
from dualgrasp.mesh.causes import MESH_CAUSE_COLOURS, MESH_CAUSES, planar_vs_3d
from dualgrasp.mesh.jaw import JawGrasps
from dualgrasp.mesh.load import load_mesh
from dualgrasp.report import document as doc
from dualgrasp.report.figures import save
from dualgrasp.report.provenance import input_record, mesh_input, provenance, results_definition
from dualgrasp.report.writer import atomic_directory, rounded, write_documents

__all__ = [
    "object_summary",
    "set_summary",
    "write_object_report",
    "write_set_report",
    "best_grasps",
    "mesh_glossary",
    "MESH_CAPTIONS",
]

# Faces drawn in the 3-D view at most (matplotlib's 3-D is slow; a subsample reads the same).
_MAX_DRAWN_FACES = 4000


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
    for r in geom.section_reasons():
        if r is not None and r != "missed":
            reasons[r] = reasons.get(r, 0) + 1
    return {
        "mesh": geom.mesh.info(),
        "grasps": len(geom),
        "normals": geom.contacts.normals,
        "unusable_sections": reasons,
        "angles": [
            {
                **d.summary(),
                "best": {
                    k: {"grasp": v, "gsi": float(d.gsi[v]), "margin_3d_rad": float(d.margin3d[v])}
                    for k, v in best_grasps(d).items()
                },
            }  # fmt: skip
            for d in decisions
        ],
        "hard_3d": HARD_SENTENCE,
    }


#: The methods of a mesh report (the verdict columns of :func:`dualgrasp.mesh.analysis.decide`).
MESH_METHOD_TEXT: dict[str, dict[str, str]] = {
    "dual": {
        "kind": "planar method",
        "description": "the paper's dual-space test on the closing-plane section: graspable when the grasp line lies in both friction double cones of the section's contour (Fact 1), blind to which way a jaw pushes",
    },  # fmt: skip
    "closed_form_2d": {
        "kind": "planar method",
        "description": "the planar Nguyen closed form on the closing-plane section, squeeze mode (the jaws close)",
    },  # fmt: skip
    "socp_3d": {
        "kind": "3-D oracle",
        "description": "exact 3-D force closure with two soft contacts (friction cone plus torsion about the normal): a second-order cone program solved by Clarabel",
    },  # fmt: skip
    "lp_3d": {
        "kind": "3-D oracle",
        "description": "3-D soft-contact force closure with each friction cone replaced by an inscribed 8-sided pyramid: a linear program (Clarabel); more conservative than the SOCP",
    },  # fmt: skip
    "closed_form_3d": {
        "kind": "3-D oracle",
        "description": "the 3-D soft-contact line test: the contact line inside both 3-D friction cones (sufficient for soft contacts)",
    },  # fmt: skip
    "hard_3d": {
        "kind": "3-D model",
        "description": f"3-D with two hard (point) contacts: {HARD_SENTENCE}",
    },  # fmt: skip
}

#: One sentence per cause of :data:`dualgrasp.mesh.causes.MESH_CAUSES`, for the glossary:
#: the one catalogue's mesh texts (:mod:`dualgrasp.causes`).
MESH_CAUSE_TEXT: dict[str, str] = texts_of("mesh")


def mesh_glossary(methods: Sequence[str]) -> dict[str, Any]:
    """The glossary of a mesh report: ``methods`` (verdict columns) and every mesh cause.

    Examples
    --------
    >>> g = mesh_glossary(["dual", "socp_3d"])
    >>> sorted(g["methods"]), len(g["causes"]) == len(MESH_CAUSES)
    (['dual', 'socp_3d'], True)
    """
    out = {m: MESH_METHOD_TEXT.get(m, {"kind": "method", "description": m.replace("_", " ")}) for m in methods}  # fmt: skip
    return {"methods": out, "causes": {c: {"text": MESH_CAUSE_TEXT[c], "colour": MESH_CAUSE_COLOURS[c]} for c in MESH_CAUSES}}  # fmt: skip


def _unit(mesh_info: dict[str, Any]) -> str:
    """The mesh's length unit as an axis shows it (a mesh file rarely states one)."""
    return str(mesh_info.get("units") or "mesh units")


def figure_mesh_view(geom: GraspGeometry, d: AngleDecision) -> Any:
    """The mesh with the best grasps drawn as jaw lines (a matplotlib 3-D Figure)."""
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    tm = geom.mesh.mesh
    tri = tm.triangles
    if len(tri) > _MAX_DRAWN_FACES:
        tri = tri[np.random.default_rng(0).choice(len(tri), _MAX_DRAWN_FACES, replace=False)]
    fig = Figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    # rasterised faces: the SVG holds one image of the surface, not thousands of paths
    ax.add_collection3d(Poly3DCollection(tri, facecolor="#c8d3e0", edgecolor="#8899aa", linewidth=0.1, alpha=0.35, rasterized=True))  # fmt: skip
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
    unit = _unit(geom.mesh.info())
    ax.set_xlabel(f"x [{unit}]", fontsize=8)
    ax.set_ylabel(f"y [{unit}]", fontsize=8)
    ax.set_zlabel(f"z [{unit}]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(f"{geom.mesh.name}: best grasps at {d.half_angle_deg:.3g} deg", fontsize=9)
    if ax.get_legend_handles_labels()[0]:  # no grasp hit the mesh: nothing to name
        ax.legend(loc="upper left", fontsize=8)
    return fig


def figure_section_dual(geom: GraspGeometry, k: int, half_angle_deg: float) -> Any:
    """Grasp ``k``'s closing-plane section (contacts, normals, cones) and its dual picture
    (a matplotlib Figure)."""
    from matplotlib.figure import Figure

    sec = geom.sections[k]
    unit = _unit(geom.mesh.info())
    fig = Figure(figsize=(10, 4.5))
    a1, a2 = fig.subplots(1, 2)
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
        a2.set_title(f"dual space: {'graspable' if r.verdict[0] else 'not graspable'} (Fact 1)", fontsize=9)  # fmt: skip
        a2.legend(fontsize=8)
        a2.set_xlabel(f"a [1 / {unit}]", fontsize=8)
        a2.set_ylabel(f"b [1 / {unit}]", fontsize=8)
    else:
        reason = "no section" if sec is None else f"section unusable: {sec.reason}"
        a2.text(0.5, 0.5, reason, ha="center", va="center", transform=a2.transAxes)
        a2.set_axis_off()  # nothing to measure: no axes to label
    a1.set_aspect("equal")
    a1.set_xlabel(f"u: along the closing axis, in the closing plane [{unit}]", fontsize=8)
    a1.set_ylabel(f"v: across the axis, in the closing plane [{unit}]", fontsize=8)
    a1.set_title(f"closing-plane section, grasp {k}", fontsize=9)
    if a1.get_legend_handles_labels()[0]:
        a1.legend(fontsize=8, loc="best")
    for ax in (a1, a2):
        ax.tick_params(labelsize=7)
    fig.tight_layout()
    return fig


#: What each mesh figure shows and how to read it.
MESH_CAPTIONS: dict[str, str] = {
    "view": (
        "The mesh (faces, pale blue; at most 4000 drawn) with the best grasp by each measure "
        "drawn as the jaw line between its two contacts: red the highest planar GSI on the "
        "closing-plane section, green the largest 3-D soft-contact line margin. Axes are the "
        "mesh's own coordinates, in its length unit."
    ),
    "section": (
        "One grasp (the best by the GSI, else by the 3-D margin) in its closing plane. Left: "
        "the section of the mesh (grey), the contour both contacts lie on (blue), the jaws "
        "(red) with their friction-cone edges (orange) and the closing axis (dashed green); "
        "u runs along the axis, v across it, in the mesh's unit. Right: the paper's dual "
        "space (a, b in 1 / length unit): jaw 1's cone maps to the segment R', jaw 2's to P'; "
        "the grasp is graspable (Fact 1) when the image of the line RP lies on both."
    ),
    "causes": (
        "For each friction half-angle (mu = tan of it below), the share of grasps on which "
        "the planar dual-space test on the closing-plane section and the exact 3-D "
        "soft-contact SOCP both decide and differ, stacked by cause (defined in the "
        "glossary). Out-of-plane and torsion are what a planar model cannot see; section "
        "is where it cannot decide; unexplained must be absent."
    ),
}


def _cause_runs(causes: dict[str, int]) -> list[Any]:
    runs: list[Any] = []
    for k, v in causes.items():
        if v:
            runs += [", " if runs else "", ("cause-name", k), f" {v}"]
    return runs or ["none"]


def _agreement_table(angles: list[dict[str, Any]]) -> list[Any]:
    """The agreement at each angle, and the closures of each method (one row per method)."""
    rows = [[f"{a['half_angle_deg']:.4g}", f"{a['mu']:.3g}", str(a["grasps"]), str(a.get("missed", 0)), str(a["disagreements"]), _cause_runs(a["causes"]), str(a["unexplained"])] for a in angles]  # fmt: skip
    out: list[Any] = [("table", ["half-angle [deg]", "mu", "grasps", "jaws missed", "disagree", "causes", "unexplained"], rows, "agreement",
                       "One row per friction half-angle (mu = its tangent): the grasps whose jaws hit "
                       "the mesh, those that missed (not counted), the grasps on which any two methods "
                       "disagree (hard_3d, never closure by theory, is not compared), those by cause "
                       "(defined in the glossary), and the unexplained ones (must be 0).")]  # fmt: skip
    methods = list(angles[0]["closure"]) if angles else []
    rows = [[[("method-name", m)], *[str(a["closure"][m]) for a in angles]] for m in methods]
    out.append(("table", ["method", *[f"closures at {a['half_angle_deg']:.4g} deg" for a in angles]], rows, "methods",
                "Grasps each method decides are force closure (graspable for the dual test), per "
                "half-angle; the planar methods decide on the closing-plane section, the 3-D "
                "ones on the mesh's contacts. Methods are defined in the glossary."))  # fmt: skip
    return out


def _object_findings(summary: dict[str, Any]) -> list[list[Any]]:
    m = summary["mesh"]
    items: list[list[Any]] = []
    for a in summary["angles"]:
        pv = a.get("planar_vs_3d") or {}
        n = sum(pv.values())
        share = f" ({100 * n / a['grasps']:.1f}%)" if a["grasps"] else ""
        items.append([f"{m['name']} at {a['half_angle_deg']:.4g} deg (mu {a['mu']:.3g}): of {a['grasps']} grasps, the planar ", ("method-name", "dual"),
                      " test and the 3-D soft-contact program ", ("method-name", "socp_3d" if "socp_3d" in a["closure"] else "closed_form_3d"),
                      f" differ on {n}{share}; any two methods disagree on {a['disagreements']} (", *_cause_runs(a["causes"]), f"); unexplained {a['unexplained']}."])  # fmt: skip
        for k, b in a.get("best", {}).items():
            items.append([f"At {a['half_angle_deg']:.4g} deg the best grasp by {'the GSI' if k == 'gsi' else 'the 3-D margin'} is grasp {b['grasp']} (GSI {b['gsi']:.3g}, 3-D margin {b['margin_3d_rad']:.3g} rad)."])  # fmt: skip
    bad = sum(summary["unusable_sections"].values())
    items.append([f"{bad} of {summary['grasps']} grasps have an unusable closing-plane section" + (f" ({', '.join(f'{k} {v}' for k, v in summary['unusable_sections'].items())})." if bad else ".")])  # fmt: skip
    items.append(
        ["3-D with hard contacts (", ("method-name", "hard_3d"), f"): {summary['hard_3d']}."]
    )
    return items


_MESH_READING = (
    "A grasp is a parallel jaw: two contacts where a line (the jaw axis) meets the surface. "
    "The planar methods decide it on the closing-plane section (the mesh cut by the plane "
    "through the axis), the 3-D ones on the mesh's contacts with soft fingers.",
    "Half-angles are in degrees (mu = their tangent); margins in radians; lengths in the "
    "mesh's own unit (a file that states none: mesh units, as given).",
    "Where the methods differ, the grasp gets one cause (the first that applies, in the "
    "glossary's order). Unexplained disagreements must be 0: any is a bug.",
)


def _object_blocks(summary: dict[str, Any], figs: dict[str, Any]) -> list[Any]:
    """One object's section: its description, the agreement tables, its figures."""
    m = summary["mesh"]
    blocks: list[Any] = [
        ("h", 2, [f"Object {m['name']}"]),
        (
            "p",
            [
                f"{m['faces']} faces, {'watertight' if m['watertight'] else 'NOT watertight'}, volume {m['volume']:.4g} "
                f"{_unit(m)}^3, {m['degenerate_faces_dropped']} degenerate faces dropped"
                + (f"; {'; '.join(m['notes'])}" if m["notes"] else "")
                + ". "
                f"{summary['grasps']} grasps, {summary['normals']} normals; unusable sections: "
                f"{', '.join(f'{k} {v}' for k, v in summary['unusable_sections'].items()) or 'none'}."
            ],
            "",
        ),  # fmt: skip
        *_agreement_table(summary["angles"]),
        ("p", ["3-D with hard contacts: " + summary["hard_3d"] + "."], ""),
    ]
    if "view" in figs:
        blocks.append(("fig", figs["view"], f"{m['name']}: the mesh with the best grasp by each measure", MESH_CAPTIONS["view"]))  # fmt: skip
    if "section" in figs:
        blocks.append(("fig", figs["section"], f"{m['name']}: closing-plane section and the dual-space picture of one grasp", MESH_CAPTIONS["section"]))  # fmt: skip
    return blocks


def _provenance(inputs: Sequence[dict[str, Any]], command: str | None, reproducible: bool, extra: dict[str, Any] | None) -> dict[str, Any]:  # fmt: skip
    return provenance(command=command, reproducible=reproducible, inputs=inputs, packages=("trimesh",), extra=extra)  # fmt: skip


def _write(tmp: Path, title: str, summary: dict[str, Any], body: list[Any], findings: list[list[Any]]) -> None:  # fmt: skip

    sections = (
        lambda s: doc.findings_section(findings),
        lambda s: doc.how_to_read_section(_MESH_READING),
        lambda s: body,
        doc.make_glossary_section(),
        doc.provenance_section,
    )
    blocks = doc.document(title, summary, sections)
    write_documents(tmp, summary, doc.render_markdown(blocks), doc.render_html(blocks))


def write_object_report(
    out: str | Path, geom: GraspGeometry, decisions: Sequence[AngleDecision], *, force: bool = False,
    inputs: Sequence[dict[str, Any]] | None = None, command: str | None = None,
    reproducible: bool = True, settings: dict[str, Any] | None = None,
) -> dict[str, Any]:  # fmt: skip
    """One object's report directory (summary.json, report.md, index.html, figures/).

    ``inputs`` (default: the mesh with its digest), ``command``, ``reproducible`` and
    ``settings`` (how the grasps were made) go to the provenance, as for every report.
    """

    summary = object_summary(geom, decisions)
    summary["glossary"] = mesh_glossary(list(summary["angles"][0]["closure"]) if summary["angles"] else [])  # fmt: skip
    summary["provenance"] = _provenance(list(inputs) if inputs is not None else [mesh_input(geom.mesh)], command, reproducible, settings)  # fmt: skip
    with atomic_directory(out, force=force) as tmp:
        figs = _object_figures(Path(tmp), geom, decisions[0], "")
        _write(Path(tmp), f"dualgrasp mesh report: {geom.mesh.name}", summary, _object_blocks(summary, figs), _object_findings(summary))  # fmt: skip
    return rounded(summary)  # as summary.json holds it


def _object_figures(tmp: Path, geom: GraspGeometry, d: AngleDecision, prefix: str) -> dict[str, Any]:  # fmt: skip
    import matplotlib

    matplotlib.rcParams["svg.hashsalt"] = "dualgrasp"  # reproducible SVG ids, as every report

    figs = {"view": save(figure_mesh_view(geom, d), tmp / "figures", f"{prefix}mesh-view")}
    best = best_grasps(d)
    k = best.get("gsi", best.get("margin_3d", 0))
    figs["section"] = save(figure_section_dual(geom, k, d.half_angle_deg), tmp / "figures", f"{prefix}section-dual")  # fmt: skip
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
        a["share"] = {
            k: (v / a["grasps"] if a["grasps"] else 0.0) for k, v in a["planar_vs_3d"].items()
        }
        a["planar_vs_3d_total"] = sum(a["planar_vs_3d"].values())
        a["share_disagree"] = a["planar_vs_3d_total"] / a["grasps"] if a["grasps"] else 0.0
        a["share_any"] = a["disagreements"] / a["grasps"] if a["grasps"] else 0.0
        angles.append(a)
    return {"objects": len(objects), "errors": errors, "angles": angles, "causes": list(MESH_CAUSES), "hard_3d": HARD_SENTENCE}  # fmt: skip


def figure_set_causes(summary: dict[str, Any]) -> Any:
    """Share of grasps where planar and 3-D disagree, stacked by cause, against the
    half-angle (a matplotlib Figure)."""
    from matplotlib.figure import Figure

    angles = summary["angles"]
    x = np.arange(len(angles))
    fig = Figure(figsize=(6.5, 4.2))
    ax = fig.subplots()
    bottom = np.zeros(len(angles))
    for cause in MESH_CAUSES:
        h = np.array([100.0 * a["share"][cause] for a in angles])
        if np.any(h > 0):
            ax.bar(x, h, bottom=bottom, color=MESH_CAUSE_COLOURS[cause], label=cause, width=0.6)
            bottom += h
    ax.set_xticks(x, [f"{a['half_angle_deg']:.3g} deg\n(mu {a['mu']:.2g})" for a in angles])
    ax.set_ylabel("grasps where planar (dual test) differs from 3-D (SOCP) [%]", fontsize=8)
    ax.set_xlabel("friction-cone half-angle [deg]", fontsize=8)
    ax.set_title(f"planar (closing-plane) vs 3-D force closure, {summary['objects']} objects", fontsize=9)  # fmt: skip
    if bottom.any():
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def _set_rows(summary: dict[str, Any]) -> tuple[list[str], list[list[Any]]]:
    """Planar (dual test) vs exact 3-D (soft SOCP): disagreements by cause, share of grasps."""
    causes = [c for c in MESH_CAUSES if any(a["planar_vs_3d"][c] for a in summary["angles"]) or c == "unexplained"]  # fmt: skip
    head = ["half-angle [deg]", "mu", "objects", "grasps", "planar vs 3-D", *[f"{c}" for c in causes], "any two methods", "by cause (any two)", "unexplained (any)"]  # fmt: skip
    rows = [
        [f"{a['half_angle_deg']:.4g}", f"{a['mu']:.3g}", str(a["objects"]), str(a["grasps"]),
         f"{a['planar_vs_3d_total']} ({100 * a['share_disagree']:.1f}%)",
         *[f"{a['planar_vs_3d'][c]} ({100 * a['share'][c]:.1f}%)" for c in causes],
         f"{a['disagreements']} ({100 * a['share_any']:.1f}%)", _cause_runs(a["causes"]),
         str(a["unexplained"])]
        for a in summary["angles"]
    ]  # fmt: skip
    return head, rows


def _set_inputs(records: Sequence[dict[str, Any]], results: str | None) -> list[dict[str, Any]]:
    out = [input_record(results or "records", kind="mesh audit results", definition=results_definition(records))]  # fmt: skip
    return out + audited_objects(records)


def audited_objects(records: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The input records of the meshes a run's records were made on, with the digests the
    run recorded (what was analysed, whatever the files hold now)."""
    out = []
    audited = {r["object"]: r.get("input", {}) for r in records if "object" in r}
    for obj in sorted(audited):
        ident = audited[obj]
        if ident.get("kind") == "file":  # the digest the audit recorded: what was analysed
            out.append(input_record(obj, kind="mesh file", sha256=ident.get("sha256") or None, path=obj))  # fmt: skip
        else:
            out.append(input_record(obj, kind="built-in mesh", definition={"builtin": obj}))
    return out


def _audited_mesh(record: dict[str, Any]) -> tuple[Any, str]:
    """The mesh a record was made on, loaded again, or None and why it cannot be.

    A file is looked for where the audit found it (``object_path``, absolute), then as
    given (relative to this directory), and used only if its digest is still the one the
    audit recorded: a mesh changed since would be re-analysed as another object.
    """
    ident = record.get("input", {})
    if ident.get("kind") != "file":
        return load_mesh(record["object"]), ""
    want = ident.get("sha256", "")
    for cand in dict.fromkeys(p for p in (record.get("object_path"), record["object"]) if p):
        if Path(cand).is_file():
            if want and file_digest(cand) != want:
                return None, f"{cand} changed since the audit (its SHA-256 is no longer the one recorded)"  # fmt: skip
            return load_mesh(cand), ""
    return None, f"{record['object']} is no longer where the audit read it"


def write_set_report(
    out: str | Path, records: Sequence[dict[str, Any]], *, detail_objects: int = 2, force: bool = False,
    results: str | None = None, command: str | None = None, reproducible: bool = True,
) -> dict[str, Any]:  # fmt: skip
    """A set's report: the causes against the angle, and the first objects in detail
    (re-analysed from the grasps their records hold).

    ``results`` (the audit's directory, named in the provenance with the digest of its
    records), ``command`` and ``reproducible`` go to the provenance, as for every report.
    """
    import matplotlib

    matplotlib.rcParams["svg.hashsalt"] = "dualgrasp"

    summary = set_summary(records)
    good = [r for r in records if "error" not in r]
    methods: list[str] = []
    for r in good:
        methods += [m for m in r["summary"]["closure"] if m not in methods]
    summary["glossary"] = mesh_glossary(methods)
    summary["provenance"] = _provenance(_set_inputs(records, results), command, reproducible, None)
    with atomic_directory(out, force=force) as tmp:
        tmp = Path(tmp)
        causes = save(figure_set_causes(summary), tmp / "figures", "causes-by-angle")
        head, rows = _set_rows(summary)
        blocks: list[Any] = [
            ("h", 2, ["The set: planar vs 3-D"]),
            ("p", [f"{summary['objects']} objects; {len(summary['errors'])} could not be read. "
                   "Planar vs 3-D: grasps where the paper's dual-space test on the closing-plane section "
                   "and the exact 3-D soft-contact SOCP both decide and differ, by cause. 'Any two methods' "
                   "also counts the 3-D oracles' own disagreements (the 8-pyramid LP against the SOCP: "
                   "linearisation); every disagreement has one cause. 3-D with hard contacts: " + HARD_SENTENCE + "."], ""),  # fmt: skip
            ("table", head, rows, "set",
             "One row per friction half-angle over every object: grasps (jaws that hit), grasps on "
             "which the planar dual test and the 3-D SOCP differ (count and share of grasps), those "
             "by cause, then the disagreements of any two methods with their causes (hard_3d, "
             "never closure by theory, is not compared), and the unexplained ones (must be 0)."),
            ("fig", causes, "share of planar-vs-3-D disagreement by cause against the friction angle", MESH_CAPTIONS["causes"]),  # fmt: skip
        ]  # fmt: skip
        for e in summary["errors"]:
            blocks.append(("p", [f"not read: {e['object']}: {e['error']}"], "bad"))
        shown: list[str] = []
        missing: list[str] = []
        for r in good:
            if r["object_key"] in shown or r["object_key"] in missing or len(shown) >= detail_objects:  # fmt: skip
                continue
            mesh, why = _audited_mesh(r)
            if mesh is None:  # named in the report, and the next object shown instead
                blocks.append(("p", [f"not re-analysed in detail: {why}; the set's numbers above are the audit's."], "bad"))  # fmt: skip
                missing.append(r["object_key"])
                continue
            shown.append(r["object_key"])
            g = r["grasps"]
            grasps = JawGrasps.build([x["point"] for x in g], [x["axis"] for x in g], [x["plane_normal"] for x in g])  # fmt: skip
            geom = grasp_geometry(mesh, grasps, normals=r.get("normals", "face"))
            decs = [
                decide(geom, q["half_angle_deg"])
                for q in good
                if q["object_key"] == r["object_key"]
            ]
            osum = object_summary(geom, decs)
            figs = _object_figures(tmp, geom, decs[0], f"{r['object_key']}-")
            blocks += _object_blocks(osum, figs)
        findings: list[list[Any]] = []
        for a in summary["angles"]:
            findings.append([f"At {a['half_angle_deg']:.4g} deg (mu {a['mu']:.3g}), over {a['objects']} objects and {a['grasps']} grasps: the planar ",
                             ("method-name", "dual"), f" test and the 3-D SOCP differ on {a['planar_vs_3d_total']} ({100 * a['share_disagree']:.1f}%); any two methods on "
                             f"{a['disagreements']} ({100 * a['share_any']:.1f}%: ", *_cause_runs(a["causes"]), f"); unexplained {a['unexplained']}."])  # fmt: skip
        findings.append([f"{summary['objects']} objects analysed; {len(summary['errors'])} could not be read."])  # fmt: skip
        _write(tmp, "dualgrasp mesh audit: planar vs 3-D force closure", summary, blocks, findings)
    return rounded(summary)  # as summary.json holds it
