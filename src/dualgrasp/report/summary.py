"""The paper report's numbers: ``summary.json`` from the analyses of a shape.

Every number the report shows is taken from this dict, already rounded to the precision
shown (:func:`num`), so report.md, index.html and summary.json agree exactly; the sections of
:mod:`dualgrasp.report.document` only lay it out.
"""

from __future__ import annotations

import math
from typing import Any

from dualgrasp import __version__
from dualgrasp.compare.analysis import Analysis, AngleResult, findings
from dualgrasp.compare.classify import CAUSE_COLOURS, CAUSE_TEXT, CAUSES
from dualgrasp.methods.registry import BUILTIN, REGISTRY
from dualgrasp.report.writer import significant

__all__ = ["CAUSE_TEXT", "METHOD_TEXT", "num", "glossary", "summarise"]

#: One line per built-in method: the registry's descriptions.
METHOD_TEXT: dict[str, str] = {m.name: m.description for m in BUILTIN}


def num(x: Any, digits: int = 6) -> Any:
    """Round a number to ``digits`` significant digits (ints and None pass through).

    Examples
    --------
    >>> num(0.13537612345), num(19.32991569), num(3), num(float("nan"))
    (0.135376, 19.3299, 3, None)
    """
    if x is None or isinstance(x, bool):
        return x
    if isinstance(x, int):
        return x
    x = float(x)
    return significant(x, digits) if math.isfinite(x) else None


def _sections(pairs: Any) -> list[list[Any]]:
    return [[num(a), num(b)] for a, b in pairs]


def _angle_summary(
    analysis: Analysis, res: AngleResult, paper: dict[str, Any] | None
) -> dict[str, Any]:
    curve, check = res.curve, res.check
    out: dict[str, Any] = {
        "half_angle_deg": num(res.half_angle_deg),
        "mu": num(math.tan(math.radians(res.half_angle_deg))),
        "optimal": {"s": num(curve.optimal_s), "gsi": num(curve.optimal_gsi)},
        "graspable_sections": _sections(curve.graspable_sections),
        "degenerate_sections": curve.degenerate_sections(),
        "gsi_sections": _sections(curve.gsi_sections),
        "discontinuities": [
            {"s": num(d.s), "before": num(d.before), "after": num(d.after)}
            for d in curve.discontinuities
        ],
        "check": {
            "pairs": check.pairs,
            "mode": check.mode,
            "band_rad": num(check.band),
            "methods": check.method_counts(),
            "causes": check.causes(),
            "unexplained": check.unexplained,
            "disagreement_table": check.disagreement_table(),
            "paper_rule_insufficient": check.paper_rule_insufficient,
            "reference": check.reference_method(),
        },
        "findings": findings(res),
        "ogp_at_corner": _ogp_at_corner(curve),
        "correlations": {
            "pairs": res.correlations["pairs"],
            "epsilon": num(res.correlations["epsilon"], 4),
            "margin": num(res.correlations["margin"], 4),
        },
        "curve": {
            "s": [num(x, 8) for x in curve.s.tolist()],
            "gsi": [num(x, 8) for x in curve.gsi.tolist()],
        },
        "audited": {name: _audit_summary(check, name) for name in check.external},
    }
    if paper is not None:
        ref = paper["angles"].get(float(res.half_angle_deg))
        if ref is not None:
            ours_gsi = out["optimal"]["gsi"]
            out["paper"] = {
                "ogp": ref["ogp"],
                "gsi": ref["gsi"],
                "sections": ref["sections"],
                "jumps": ref["jumps"],
                "gsi_relative_difference": num((ours_gsi - ref["gsi"]) / ref["gsi"], 3)
                if ours_gsi
                else None,
            }
    return out


def _ogp_at_corner(curve: Any) -> bool:
    """The OGP sits on a corner (where the contact normal is undefined): the GSI curve's
    :attr:`~dualgrasp.dual.gsi.GsiCurve.optimal_corner` where it has one."""
    return curve.optimal_corner is not None


def glossary(method_names: list[str], external: set[str]) -> dict[str, Any]:
    """The glossary: every method named (from the registry) and every cause (from
    :data:`dualgrasp.compare.classify.CAUSE_TEXT`), JSON-ready.

    Examples
    --------
    >>> g = glossary(["dual", "mine"], {"mine"})
    >>> g["methods"]["dual"]["decides"], g["methods"]["mine"]["kind"], len(g["causes"])
    ('sign_blind', 'external', 7)
    """
    methods: dict[str, Any] = {}
    for name in method_names:
        m = REGISTRY.get(name)
        if m is None or name in external:
            methods[name] = {
                "kind": "external",
                "decides": "force_closure",
                "tier": "external",
                "backend": None,
                "description": "your own function, audited: its verdicts are compared with the "
                "reference oracle and its disagreements diagnosed, not used for the causes",
            }
        else:
            methods[name] = {
                "kind": "built-in",
                "decides": m.decides,
                "tier": m.tier,
                "backend": m.backend,
                "description": m.description,
            }
    causes = {c: {"text": CAUSE_TEXT[c], "colour": CAUSE_COLOURS[c]} for c in CAUSES}
    return {"methods": methods, "causes": causes}


def _audit_summary(check: Any, name: str) -> dict[str, Any]:
    d = check.diagnosis[name]
    counts = check.methods[name].counts()
    f = next(x for x in check.findings() if x.method == name)
    return {
        "verdict": f.verdict,
        "fails": f.fails,
        "headline": f.headline(),
        "parameter": f.parameter,
        "also": list(f.also),
        "closest": f.closest,
        "explained_percent": num(100 * f.explained, 4) if f.explained is not None else None,
        "compared": f.compared,
        "pattern": d.pattern,
        "variant": d.variant,
        "explained": num(d.explained, 4),
        "coverage": num(d.coverage, 4),
        "disagreements": d.disagreements,
        "extra": d.extra,
        "missing": d.missing,
        "errors": d.errors,
        "first_error": d.first_error,
        "verdicts": counts,
        "description": d.describe(examples=3),
        "examples": [
            {
                k: (num(v) if isinstance(v, float) else v)
                for k, v in e.items()
                if k in ("source", "i", "j", "s1", "s2", "margin_rad", "explained")
            }
            for e in d.examples[:6]
        ],
    }


#: What the report's first section shows of each audited method (``summary["findings"]``).
_FINDING_KEYS = ("verdict", "fails", "pattern", "parameter", "also", "explained_percent", "disagreements", "compared", "errors", "closest", "headline")  # fmt: skip


def summarise(
    analyses: list[Analysis],
    figures: dict[str, dict[str, Any]],
    *,
    paper: dict[str, Any] | None = None,
    paper_shape: str | None = None,
    residual_note: str | None = None,
    provenance: dict[str, Any] | None = None,
    timings: bool = True,
) -> dict[str, Any]:
    """The summary dict: every number the report shows, rounded as shown.

    Parameters
    ----------
    analyses : list of Analysis
    figures : dict
        Per shape index (as str): the figure files, ``{"workspace": {angle: {"svg", "png"}}, ...}``.
    paper, paper_shape, residual_note
        The paper's published values, the name of the shape they belong to, and the note
        on the residual, shown beside ours for that shape.
    provenance : dict, optional
        The provenance block (:func:`dualgrasp.report.provenance.provenance`).
    timings : bool
        Record each method's wall time under the separate key ``timings`` (False: None, so
        that the same input writes the same bytes).
    """
    shapes = []
    for k, a in enumerate(analyses):
        use_paper = paper if (paper is not None and a.shape.name == paper_shape) else None
        info = a.shape.info()
        entry: dict[str, Any] = {
            "name": a.shape.name,
            "kind": a.shape.kind,
            "perimeter": num(a.shape.perimeter),
            "area": num(a.shape.area),
            "convex": a.shape.convex,
            "corners": [num(c) for c in info["corners"]],
            "source": info["source"],
            "notes": info["notes"],
            "base": {
                "s": num(a.base),
                "point": [num(x) for x in a.angles[0].curve.base_point],
                "normal": [num(x) for x in a.angles[0].curve.base_normal],
            },
            "samples": a.samples,
            "mode": a.mode,
            "base_height": num(a.base_height),
            "angles": [_angle_summary(a, r, use_paper) for r in a.angles],
            "figures": figures.get(str(k), {}),
        }
        if use_paper is not None:
            entry["paper"] = {"perimeter": use_paper["perimeter"], "note": residual_note}
        shapes.append(entry)
    causes_present = sorted(
        {c for s in shapes for ang in s["angles"] for c, v in ang["check"]["causes"].items() if v},
        key=CAUSES.index,
    )
    names: list[str] = []
    external: set[str] = set()
    for a in analyses:
        for r in a.angles:
            external |= set(r.check.external)
            names += [m for m in r.check.methods if m not in names]
    out: dict[str, Any] = {
        "generator": f"dualgrasp {__version__}",
        "provenance": provenance or {},
        "shapes": shapes,
        "causes_present": causes_present,
        "cause_text": {c: CAUSE_TEXT[c] for c in causes_present},
        "glossary": glossary(names, external),
        "unexplained": sum(ang["check"]["unexplained"] for s in shapes for ang in s["angles"]),
        "timings": _timings(analyses) if timings else None,
    }
    found = [
        {"shape": s["name"], "half_angle_deg": ang["half_angle_deg"], "method": m}
        | {k: au[k] for k in _FINDING_KEYS}
        for s in shapes
        for ang in s["angles"]
        for m, au in ang["audited"].items()
    ]
    if found:  # only a report that audits methods has the key (a plain one stays as it was)
        out["findings"] = found
    return out


def _timings(analyses: list[Analysis]) -> dict[str, Any]:
    """Wall seconds per method, shape and angle: kept apart from the numbers of the report."""
    return {
        "unit": "s",
        "shapes": [
            {
                "name": a.shape.name,
                "angles": [
                    {
                        "half_angle_deg": num(r.half_angle_deg),
                        "methods": {k: num(v, 3) for k, v in r.check.seconds().items()},
                    }
                    for r in a.angles
                ],
            }
            for a in analyses
        ],
    }
