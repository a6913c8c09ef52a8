"""``dualgrasp mesh ...``: parallel-jaw grasps on 3-D meshes, planar (closing plane) vs 3-D.

Sub-commands::

    dualgrasp mesh info MESH [--json]
    dualgrasp mesh sample MESH --out GRASPS.json [--force] [--grasps N] [--sampler antipodal|uniform|mixed] [--seed S]
    dualgrasp mesh check MESH (--angle DEG | --mu MU)... [--grasps N | --grasp-file F] [--normals face|vertex] [--per-grasp] [--json]
    dualgrasp mesh report MESH (--angle DEG | --mu MU)... --out DIR [--force] [--grasps N | --grasp-file F]
    dualgrasp mesh audit SET... (--angle DEG | --mu MU)... --out RESULTS [--grasps N] [--objects K] [--workers K] [--scheduler S]
    dualgrasp mesh report --from RESULTS --out DIR [--force]
    dualgrasp mesh scores SET... (--graspnet PATH | --dexnet PATH | --method SPEC)... --out RESULTS [--report DIR] [--grasps N] [--objects K]

Every output goes through the project's one guarded path (dualgrasp._files): checked before
any work, written atomically, a previous report replaced only when it holds exactly the files
its manifest lists (--force otherwise), never /, home, the working directory, a mount point,
a symbolic link or a folder holding an input.

MESH is a mesh file (.obj, .stl, .ply, .off, .glb) or a built-in primitive (box, cylinder,
sphere); SET a directory of meshes, a mesh file, or a published set (pybullet:random_urdfs,
pybullet:objects; ``pip install 'dualgrasp[objects]'``).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from dualgrasp.cli._common import (
    add_angle_options,
    add_exit_zero_option,
    add_force_option,
    angles_from,
    emit_json,
    findings_status,
    int_in,
    mesh_scheduler,
    number_in,
    positive_int,
    workers_from,
)
from dualgrasp.config import MESH_GRASPS, MESH_MAX_GRASPS, MESH_SAMPLING_MU, MESH_SEED

SAMPLERS = ("antipodal", "uniform", "mixed")


#: --grasps (checked before the mesh loads), --seed (NumPy's generators take no negative seed)
grasp_count = int_in(1, MESH_MAX_GRASPS, "grasps (about 2.5 ms each)")
seed_value = int_in(0)


#: --sampling-mu: a finite friction coefficient >= 0
sampling_mu = number_in(0.0)


def _friction_list(text: str) -> tuple[float, ...]:
    from dualgrasp.cli.score import friction_list

    return friction_list(text)


def _mesh_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("mesh", metavar="MESH", help="a mesh file (.obj .stl .ply .off .glb) or box, cylinder, sphere")  # fmt: skip


def _grasp_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("grasps")
    g.add_argument("--grasps", type=grasp_count, default=MESH_GRASPS, metavar="N", help=f"grasps to sample (default {MESH_GRASPS})")  # fmt: skip
    g.add_argument("--sampler", choices=SAMPLERS, default="mixed", help="antipodal (Dex-Net style), uniform over axes, or half each (default)")  # fmt: skip
    g.add_argument("--sampling-mu", type=sampling_mu, default=MESH_SAMPLING_MU, metavar="MU", help=f"friction cone of the antipodal sampler (default {MESH_SAMPLING_MU:g})")  # fmt: skip
    g.add_argument(
        "--seed", type=seed_value, default=MESH_SEED, help=f"sampler seed (default {MESH_SEED})"
    )
    g.add_argument(
        "--grasp-file", metavar="FILE", help="your own grasps (JSON) instead of sampling"
    )
    g.add_argument("--normals", choices=("face", "vertex"), default="face", help="contact normals: the hit face's or interpolated vertex normals")  # fmt: skip


def _set_options(q: argparse.ArgumentParser) -> None:
    """The options of a run over an object set (``audit``, ``scores``)."""
    q.add_argument("--objects", type=positive_int, metavar="K", help="the first K objects of each set")  # fmt: skip
    q.add_argument("--seed", type=seed_value, default=MESH_SEED)
    q.add_argument("--normals", choices=("face", "vertex"), default="face")
    q.add_argument("--workers", type=positive_int, metavar="K", help="worker processes (default: the cores)")  # fmt: skip
    q.add_argument("--scheduler", type=mesh_scheduler, default="processes", metavar="S", help="processes (default), threads, sync, or a distributed scheduler address")  # fmt: skip
    q.add_argument("--out", required=True, metavar="RESULTS", help="results directory (re-run to resume)")  # fmt: skip


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "mesh", help="parallel-jaw grasps on 3-D meshes: the closing-plane (planar) analysis vs 3-D force closure",
        description=__doc__.split("\n\n", 1)[0] if __doc__ else None,
    )  # fmt: skip
    msub = p.add_subparsers(dest="mesh_command", metavar="SUBCOMMAND", required=True, parser_class=type(p))  # fmt: skip

    q = msub.add_parser("info", help="vertices, faces, watertight, volume, units of a mesh")
    _mesh_arg(q)
    q.add_argument("--json", action="store_true", help="print JSON")
    q.set_defaults(run=run_info)

    q = msub.add_parser("sample", help="sample jaw grasps and write them as a grasp file")
    _mesh_arg(q)
    _grasp_options(q)
    q.add_argument("--out", required=True, metavar="FILE", help="the grasp file to write (JSON; a new file, or --force to replace one)")  # fmt: skip
    q.add_argument("--force", action="store_true", help="replace --out if it exists (never a symbolic link or an input)")  # fmt: skip
    q.set_defaults(run=run_sample)

    q = msub.add_parser("check", help="every grasp by the planar and the 3-D methods; causes of disagreement")  # fmt: skip
    _mesh_arg(q)
    add_angle_options(q, multiple=True)
    _grasp_options(q)
    q.add_argument("--per-grasp", action="store_true", help="also list every grasp (JSON: verdicts, margins, cause)")  # fmt: skip
    q.add_argument("--json", action="store_true", help="print JSON")
    add_exit_zero_option(q)
    q.set_defaults(run=run_check)

    q = msub.add_parser("report", help="a report for one mesh, or for an audit's results (--from)")
    q.add_argument("mesh", metavar="MESH", nargs="?", help="a mesh file or built-in primitive")
    q.add_argument("--from", dest="results", metavar="RESULTS", help="an audit's results directory")  # fmt: skip
    add_angle_options(q, multiple=True, required=False)
    _grasp_options(q)
    q.add_argument("--out", required=True, metavar="DIR", help="the report directory (replaced atomically; only an empty one or a previous report)")  # fmt: skip
    add_force_option(q)
    q.set_defaults(run=run_report)

    q = msub.add_parser("audit", help="an object set, one Dask task per object and angle, resumable")  # fmt: skip
    q.add_argument("sets", metavar="SET", nargs="+", help="a directory, a mesh file, or pybullet:random_urdfs / pybullet:objects")  # fmt: skip
    add_angle_options(q, multiple=True)
    q.add_argument("--grasps", type=grasp_count, default=MESH_GRASPS, metavar="N", help=f"grasps per object (default {MESH_GRASPS}; half antipodal, half uniform)")  # fmt: skip
    _set_options(q)
    add_exit_zero_option(q)
    q.set_defaults(run=run_audit)

    q = msub.add_parser("scores", help="an object set's benchmark scores against the exact scores, one Dask task per object, resumable")  # fmt: skip
    q.add_argument("sets", metavar="SET", nargs="+", help="a directory, a mesh file, or pybullet:random_urdfs / pybullet:objects")  # fmt: skip
    q.add_argument("--graspnet", action="append", default=[], metavar="PATH", help="a graspnetAPI checkout (or its quality.py) to score with (repeatable)")  # fmt: skip
    q.add_argument("--dexnet", action="append", default=[], metavar="PATH", help="a Dex-Net checkout (or its quality.py) to score with (repeatable)")  # fmt: skip
    q.add_argument("--graspnet-qp", action="append", default=[], metavar="PATH", help="a graspnetAPI checkout: its grasp_quality with force_closure_qp (needs cvxopt; repeatable)")  # fmt: skip
    q.add_argument("--dexnet-qp", action="append", default=[], metavar="PATH", help="a Dex-Net checkout: its grasp_quality with force_closure_qp (needs cvxopt; repeatable)")  # fmt: skip
    q.add_argument("--soft-fingers", type=int, choices=(0, 1), default=1, help="the QP's soft_fingers (default 1, as their configurations)")  # fmt: skip
    q.add_argument("--method", action="append", default=[], metavar="SPEC", help="your closure test, module:function, f(points, normals, mu) (repeatable)")  # fmt: skip
    q.add_argument("--friction", type=_friction_list, default=None, metavar="LIST", help="the friction list, in the order tried (default GraspNet's 1.2,1,0.8,0.6,0.4,0.2)")  # fmt: skip
    q.add_argument("--grasps", type=grasp_count, default=MESH_GRASPS, metavar="N", help=f"antipodal grasps sampled per object (default {MESH_GRASPS})")  # fmt: skip
    q.add_argument("--sampling-mu", type=sampling_mu, default=MESH_SAMPLING_MU, metavar="MU", help=f"friction cone of the antipodal sampler (default {MESH_SAMPLING_MU:g})")  # fmt: skip
    _set_options(q)
    q.add_argument("--report", metavar="DIR", help="also write the research comparison report here (replaced atomically)")  # fmt: skip
    add_force_option(q)
    add_exit_zero_option(q)
    q.set_defaults(run=run_scores)


def run_info(args: argparse.Namespace) -> int:
    from dualgrasp.mesh.load import load_mesh

    m = load_mesh(args.mesh)
    info = m.info()
    if args.json:
        emit_json(info)
        return 0
    lo, hi = info["bounds"]
    print("\n".join([
        f"name        {info['name']}",
        f"vertices    {info['vertices']}",
        f"faces       {info['faces']}",
        f"watertight  {'yes' if info['watertight'] else 'NO: ray hits and sections are taken as they come'}",
        f"degenerate  {info['degenerate_faces_dropped']} zero-area faces dropped",
        f"volume      {info['volume']:.6g}" + ("" if info["watertight"] else " (convex hull)"),
        f"area        {info['area']:.6g}",
        f"bounds      [{', '.join(f'{x:.6g}' for x in lo)}] to [{', '.join(f'{x:.6g}' for x in hi)}]",  # significant digits: a mesh 1e-6 across read as 0
        f"units       {info['units'] or 'none stated (coordinates as given)'}",
        *[f"note        {n}" for n in info["notes"]],
    ]))  # fmt: skip
    return 0


def _grasps(args: argparse.Namespace, mesh: Any) -> Any:
    from dualgrasp.mesh import sampling
    from dualgrasp.mesh.grasp_file import read_jaw_grasps

    if getattr(args, "grasp_file", None):
        return read_jaw_grasps(args.grasp_file)
    cone = math.atan(args.sampling_mu)
    if args.sampler == "antipodal":
        return sampling.antipodal_grasps(mesh, args.grasps, cone=cone, seed=args.seed)
    if args.sampler == "uniform":
        return sampling.uniform_grasps(mesh, args.grasps, seed=args.seed)
    return sampling.mixed_grasps(mesh, args.grasps, cone=cone, seed=args.seed)


def _grasp_inputs(args: argparse.Namespace) -> list[str]:
    return [args.grasp_file] if getattr(args, "grasp_file", None) else []


def run_sample(args: argparse.Namespace) -> int:
    from dualgrasp._files import check_output_file
    from dualgrasp.mesh.grasp_file import write_jaw_grasps
    from dualgrasp.mesh.load import load_mesh

    check_output_file(args.out, inputs=[args.mesh, *_grasp_inputs(args)], force=args.force)
    mesh = load_mesh(args.mesh)
    g = _grasps(args, mesh)
    write_jaw_grasps(args.out, g)
    print(f"{mesh.name}: {len(g)} grasps written to {args.out}")
    return 0


def _analyse(args: argparse.Namespace) -> tuple[Any, Any, list[Any]]:
    from dualgrasp.mesh.analysis import decide, grasp_geometry
    from dualgrasp.mesh.load import load_mesh

    mesh = load_mesh(args.mesh)
    geom = grasp_geometry(mesh, _grasps(args, mesh), normals=args.normals)
    return mesh, geom, [decide(geom, deg) for deg in angles_from(args)]


def _per_grasp(geom: Any, d: Any) -> list[dict[str, Any]]:
    from dualgrasp.mesh.causes import MESH_CAUSES

    out = []
    reasons = geom.section_reasons()
    for k in range(len(geom)):
        out.append({
            "grasp": k,
            "p1": geom.contacts.p1[k].tolist(), "p2": geom.contacts.p2[k].tolist(),
            "verdicts": {m: int(v[k]) for m, v in d.verdicts.items()},
            "margin_3d_rad": float(d.margin3d[k]), "margin_planar_rad": float(d.planar_margin[k]),
            "gsi": float(d.gsi[k]),
            "section": None if reasons[k] == "missed" else (reasons[k] or "ok"),
            "cause": MESH_CAUSES[d.cause[k]] if d.cause[k] >= 0 else None,
        })  # fmt: skip
    return out


def run_check(args: argparse.Namespace) -> int:
    from dualgrasp.config import MESH_ORACLES
    from dualgrasp.mesh.jaw import ray_backend

    mesh, geom, decisions = _analyse(args)
    out = {
        "mesh": mesh.info(), "grasps": len(geom), "ray_backend": ray_backend(mesh),
        "oracles_3d": list(MESH_ORACLES),
        "angles": [{**d.summary(), **({"per_grasp": _per_grasp(geom, d)} if args.per_grasp else {})} for d in decisions],
    }  # fmt: skip
    unexplained = sum(a["unexplained"] for a in out["angles"])
    if args.json:
        emit_json(out)
    else:
        missed = out["angles"][0]["missed"] if out["angles"] else 0
        miss = (
            f", {missed} missing the mesh (a jaw's ray hits nothing: no verdict)" if missed else ""
        )
        print(f"{mesh.name}: {len(geom)} grasps{miss} ({'watertight' if mesh.watertight else 'NOT watertight'}, rays: {out['ray_backend']}); 3-D oracles: {', '.join(out['oracles_3d'])}")  # fmt: skip
        for a in out["angles"]:
            closures = ", ".join(f"{k} {v}" for k, v in a["closure"].items())
            causes = ", ".join(f"{k} {v}" for k, v in a["causes"].items() if v) or "none"
            print(f"  {a['half_angle_deg']:.4g} deg (mu {a['mu']:.3g}): closure {closures}")
            print(f"      disagreements {a['disagreements']}: {causes}; unexplained {a['unexplained']}")  # fmt: skip
        print(f"  hard contacts: {out['angles'][0]['hard_3d']}" if out["angles"] else "")
    problems = [f"{unexplained} unexplained disagreements"] if unexplained else []
    return findings_status("mesh check", problems, args.exit_zero)


def run_report(args: argparse.Namespace) -> int:
    from dualgrasp._files import check_output_dir
    from dualgrasp.errors import InputError
    from dualgrasp.mesh.audit import load_records
    from dualgrasp.report.mesh import write_object_report, write_set_report

    if args.results and args.mesh:
        raise InputError("give either MESH or --from RESULTS, not both")
    inputs = [args.results] if args.results else [x for x in [args.mesh, *_grasp_inputs(args)] if x]  # fmt: skip
    # every rule of --out and a write probe, before the analysis (dualgrasp._files)
    out = check_output_dir(args.out, kind="report", inputs=inputs, force=args.force)
    if args.results:
        records = load_records(args.results)
        # the meshes the report re-analyses are inputs too: never inside what is replaced
        check_output_dir(out, kind="report", inputs=sorted({r["object"] for r in records}), force=args.force)  # fmt: skip
        s = write_set_report(out, records, force=args.force, results=args.results)
        for a in s["angles"]:
            print(f"{a['half_angle_deg']:.4g} deg: {a['grasps']} grasps on {a['objects']} objects, disagree {100 * a['share_disagree']:.1f}%, unexplained {a['unexplained']}")  # fmt: skip
        print(f"report written to {args.out}")
        return 0
    if not args.mesh:
        raise InputError("give a MESH or --from RESULTS")
    if angles_from(args) is None:
        raise InputError("give --angle DEG or --mu MU")
    mesh, geom, decisions = _analyse(args)
    write_object_report(out, geom, decisions, force=args.force, inputs=_report_inputs(args, mesh), settings=_grasp_settings(args))  # fmt: skip
    print(f"report written to {args.out}")
    return 0


def _report_inputs(args: argparse.Namespace, mesh: Any) -> list[dict[str, Any]]:
    """The report's inputs with their digests: the mesh, and the grasp file if one was given."""
    from dualgrasp.report.provenance import input_record, mesh_input

    out = [mesh_input(mesh)]
    if getattr(args, "grasp_file", None):
        out.append(input_record(args.grasp_file, kind="grasp file", path=args.grasp_file))
    return out


def _grasp_settings(args: argparse.Namespace) -> dict[str, Any]:
    """How the grasps were made (the provenance of sampled grasps is their settings)."""
    if getattr(args, "grasp_file", None):
        return {"grasps": "from the grasp file", "normals": args.normals}
    return {"grasps": args.grasps, "sampler": args.sampler, "sampling_mu": args.sampling_mu, "seed": args.seed, "normals": args.normals}  # fmt: skip


def run_audit(args: argparse.Namespace) -> int:
    from dualgrasp._files import check_output_dir
    from dualgrasp.mesh.audit import AuditSpec, load_records
    from dualgrasp.mesh.audit import run_audit as run
    from dualgrasp.mesh.objects import resolve_set

    # RESULTS: new, empty or a mesh audit's; writable, with room; before any mesh loads
    check_output_dir(args.out, kind="mesh-audit", inputs=args.sets)
    workers = workers_from(args, "mesh audit")
    objects: list[str] = []
    for spec in args.sets:
        objects += [str(p) for p in resolve_set(spec, limit=args.objects)]
    angles = tuple(round(a, 4) for a in angles_from(args))
    spec = AuditSpec(tuple(objects), angles, args.grasps, args.seed, args.normals)
    r = run(spec, args.out, scheduler=args.scheduler, workers=workers)
    recs = [x for x in load_records(args.out) if x["object"] in set(objects)]
    unexplained = sum(x["summary"]["unexplained"] for x in recs if "error" not in x)
    print(f"{r.tasks} tasks ({len(objects)} objects x {len(angles)} angles): {r.done - r.skipped} run, {r.skipped} done before, {r.failed} failed, {r.seconds:.1f} s; unexplained {unexplained}", file=sys.stdout)  # fmt: skip
    problems = []
    if unexplained:
        problems.append(f"{unexplained} unexplained disagreements")
    if r.failed:
        problems.append(f"{r.failed} tasks failed (their records hold the error)")
    return findings_status("mesh audit", problems, args.exit_zero)


def run_scores(args: argparse.Namespace) -> int:
    from dualgrasp._files import check_output_dir
    from dualgrasp.config import GRASPNET_FRICTION
    from dualgrasp.diagnosis.gate import problems
    from dualgrasp.diagnosis.scores import audit_probes
    from dualgrasp.errors import InputError
    from dualgrasp.mesh.objects import resolve_set
    from dualgrasp.mesh.scores import ScoreSpec, load_score_records, load_scorer
    from dualgrasp.mesh.scores import run_scores as run
    from dualgrasp.report.provenance import command_line
    from dualgrasp.report.scores import score_set_summary, write_score_report

    scorers = tuple(f"{kind}={p}" for kind, paths in (("graspnet", args.graspnet), ("dexnet", args.dexnet), ("graspnet-qp", args.graspnet_qp), ("dexnet-qp", args.dexnet_qp), ("method", args.method)) for p in paths)  # fmt: skip
    if not scorers:
        raise InputError("give a scorer: --graspnet PATH, --dexnet PATH, --graspnet-qp PATH, --dexnet-qp PATH or --method SPEC")  # fmt: skip
    # RESULTS (and the report): new, empty or ours; writable, with room; before any mesh loads
    check_output_dir(args.out, kind="mesh-scores", inputs=args.sets)
    if args.report:
        res, rep = Path(args.out).resolve(), Path(args.report).resolve()
        if rep == res or res in rep.parents or rep in res.parents:
            raise InputError(f"--report {args.report}: the report and the results directory ({args.out}) must be apart")  # fmt: skip
        check_output_dir(args.report, inputs=args.sets, force=args.force)
    functions = {
        s: load_scorer(s, soft_fingers=args.soft_fingers) for s in scorers
    }  # a bad checkout: one line, first
    workers = workers_from(args, "mesh scores")
    objects: list[str] = []
    for spec in args.sets:
        objects += [str(p) for p in resolve_set(spec, limit=args.objects)]
    friction = args.friction or GRASPNET_FRICTION
    spec = ScoreSpec(tuple(objects), scorers, friction, args.grasps, args.seed, args.normals, args.sampling_mu, soft_fingers=args.soft_fingers)  # fmt: skip
    r = run(spec, args.out, scheduler=args.scheduler, workers=workers)
    recs = [x for x in load_score_records(args.out) if x["object"] in set(objects)]
    probes = {s: audit_probes(f, friction=friction) for s, f in functions.items()}
    totals = score_set_summary(recs, probes, friction)["scorers"]  # what the report says too
    print(f"{r.tasks} objects: {r.done - r.skipped} run, {r.skipped} done before, {r.failed} failed, {r.seconds:.1f} s")  # fmt: skip
    found = []
    for s, f in probes.items():
        t = totals.get(s, {"compared": 0, "differ": 0, "unexplained": [], "errors": 0})
        n, d, u, raised = t["compared"], t["differ"], len(t["unexplained"]), t["errors"]
        print(f"  {s}: {d:,} of {n:,} scores differ from the exact ones ({100 * d / max(n, 1):.2f}%), unexplained {u:,}; probes: {f.finding().headline()}")  # fmt: skip
        if d or u:
            found.append(f"{s}: {d:,} scores differ ({u:,} unexplained)")
        if raised:
            found.append(f"{s} raised on {raised:,} sampled grasps")
        found += problems([f.finding()])
    if args.report:
        write_score_report(args.report, recs, probes, friction=friction, force=args.force, results=args.out, command=command_line(), settings={"grasps": args.grasps, "sampling_mu": args.sampling_mu, "seed": args.seed, "normals": args.normals})  # fmt: skip
        print(f"  report: {args.report}")
    if r.failed:
        found.append(f"{r.failed} objects failed (their records hold the error)")
    return findings_status("mesh scores", found, args.exit_zero)
