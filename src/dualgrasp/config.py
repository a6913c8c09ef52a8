"""The project's vocabulary: every tolerance, default and choice, and the checks of user values.

One place, imported by every layer and importing nothing but the standard library (numpy
neither), so the command line reads its defaults from here without loading the numerical
stack, and a reader finds each number once, with the reason it has that value. The method
these numbers serve is written in ``docs/method.md``; each constant names its section
by the heading's anchor (``docs/method.md#oracles``).

Angles: ``theta`` is the friction-cone half-angle in **radians** at pair level (the
functions over arrays); ``half_angle_deg`` is the same angle in **degrees** at the user level
(the CLI, :func:`dualgrasp.crosscheck`, reports). ``mu = tan(theta)``.

Verdicts are :class:`Verdict` values stored as int8: 1 force closure (or graspable for the
sign-blind dual methods), 0 not, -1 undecided. "Undecided" is the verdict; "inconclusive" is
only the cause given to a pair whose solver did not report Solved.

Examples
--------
>>> Verdict.CLOSURE == 1, Verdict(-1).name
(True, 'UNDECIDED')
>>> check_half_angle_deg(30), check_half_angle_deg("90")
Traceback (most recent call last):
...
dualgrasp.errors.InputError: half-angle must be in [0, 90) degrees, got '90'
>>> check_band(DEFAULT_BAND)
1e-07
"""

from __future__ import annotations

import enum
import math
import os
from typing import Any

from dualgrasp.errors import InputError

# The rules of a friction value live with it (dualgrasp.friction); they are exported here too.
from dualgrasp.friction import check_half_angle_deg, check_theta

__all__ = [
    "Verdict",
    "MODES",
    "SOLVER_CHOICES",
    "DEFAULT_BAND",
    "DEFAULT_SAMPLES",
    "DEFAULT_BASE_HEIGHT",
    "COINCIDENT_RTOL",
    "VERDICT_GUARD",
    "TAU",
    "EDGE_LP_HALF_ANGLES",
    "CORNER_CLEARANCE",
    "DEFAULT_SLICE",
    "MAX_PAIRS",
    "OUTPUT_MIN_FREE_BYTES",
    "MAX_RECORD_BYTES",
    "OUTPUT_MAX_FILES",
    "MESH_MAX_RECORD_BYTES",
    "MESH_CERT_GAP_RTOL",
    "MESH_CERT_REVERSAL_SIN",
    "MESH_CERT_AREA_RTOL",
    "MESH_CERT_TOL_MARGIN",
    "MESH_MAX_FACES",
    "REPORT_DIGITS",
    "TIE_RTOL",
    "QUADRATURE_ERROR_FLOOR",
    "MESH_MAX_VERTICES",
    "OUTPUT_MAX_MARKER_BYTES",
    "PAIR_BYTES_BASE",
    "PAIR_BYTES_FAST",
    "PAIR_BYTES_SOLVER",
    "PAIR_BYTES_EPSILON",
    "MAX_WORKERS",
    "MAX_FILE_BYTES",
    "MAX_JSON_DEPTH",
    "MAX_VERTICES",
    "MAX_SVG_ELEMENTS",
    "MAX_SVG_USE_DEPTH",
    "MAX_SVG_SEGMENTS",
    "MAX_MASK_PIXELS",
    "MAX_WORK_BYTES",
    "MAX_COORDINATE",
    "MIN_EXTENT",
    "MAX_AXIS_RATIO",
    "MAX_SUPERELLIPSE_N",
    "MAX_BASE_HEIGHT",
    "check_base_height",
    "check_spacing",
    "check_work",
    "format_bytes",
    "check_half_angle_deg",
    "check_theta",
    "check_mode",
    "check_band",
    "check_positive_int",
    "available_cores",
    "default_workers",
    "cap_workers",
    "MAX_CROSSING_PAIRS",
    "MAX_JSON_VALUES",
    "MAX_CSV_LINES",
    "MAX_CONTACT_PAIRS",
    "MAX_MASK_CONTOUR_CELLS",
    "ROBUST_SIGMA_FRACTION",
    "ROBUST_DRAWS",
    "ROBUST_PARALLEL_DET",
    "ROBUST_VERTEX_MERGE",
    "COMPARE_SAMPLES",
    "COMPARE_MAP_FACTOR",
    "COMPARE_EXACT_MAX_VERTICES",
    "BOOTSTRAP_RESAMPLES",
    "CONFIDENCE_LEVEL",
    "COMPARE_SEED",
    "GAUSS_NODES",
    "CONTOUR_TABLE_POINTS",
    "MC_CHUNK",
    "MIN_MU_RTOL",
    "MIN_MU_MAX",
    "MIN_MU_FLOOR",
    "MIN_MU_BAND",
    "MIN_MU_MAX_ROUNDS",
    "MIN_MU_SOLVER_BATCH",
    "MIN_MU_SOLVER_SETTINGS",
]


class Verdict(enum.IntEnum):
    """A method's answer on one pair (stored as int8 in arrays)."""

    CLOSURE = 1
    NO_CLOSURE = 0
    UNDECIDED = -1


#: Finger orientations a verdict may use (docs/method.md#oracles): ``any`` either,
#: ``squeeze`` F1 . d >= 0 (the fingers push towards each other), ``spread`` F1 . d <= 0.
MODES: tuple[str, ...] = ("any", "squeeze", "spread")

#: How the conic programs are solved: Clarabel called directly, through cvxpy, or both
#: (the registry's backends; ``both`` runs every program on each).
SOLVER_CHOICES: tuple[str, ...] = ("direct", "cvxpy", "both")

#: The built-in methods run when the user names none (``--methods``), in report order. Here,
#: not in the registry, so that building the command line's help imports no method.
DEFAULT_METHODS: tuple[str, ...] = ("dual", "dual_projective", "closed_form", "lp", "socp")
#: The n-contact oracles run when the user names none (``check --grasps FILE``), likewise.
DEFAULT_GRASP_METHODS: tuple[str, ...] = ("socp", "lp", "lp_circumscribed", "hull", "closed_form")

#: Half-width of the boundary band, radians (docs/method.md#causes). Pairs whose
#: closed-form margin is within it are decided differently by exact arithmetic, a solver
#: with tolerance 1e-8 and the dual construction's floating point: none of them is a bug.
#: Measured: outside 1e-7 rad every Solved program's optimum clears TAU (the smallest, the
#: edge LP's, is about m/4 = 2.5e-8 at margin m = 1e-7), inside it some do not.
DEFAULT_BAND = 1e-7

#: Contacts sampled on a shape when the user gives no number (N; N (N - 1) ordered pairs).
DEFAULT_SAMPLES = 200

#: y_R, the height at which the base contact R is placed in the dual construction
#: (docs/method.md#dual-map). Any non-zero value gives the same verdicts (Fact 1).
DEFAULT_BASE_HEIGHT = 5.0

#: How far from 1 a normal's length may be: arrays handed to a computation (the closed form,
#: the programs, the dual test) are refused beyond it, and contacts read from a file or a
#: list are normalised, with a note where a length was off by more
#: (:mod:`dualgrasp.geometry.checks`, the one input policy).
UNIT_NORMAL_TOL = 1e-6

#: Contacts closer than this, relative to the pair's length scale (rho and the coordinates'
#: magnitude), are "coincident": their chord is rounding noise and rank G < 3. The one
#: coincidence tolerance of every method (docs/method.md#causes, ``degenerate``).
COINCIDENT_RTOL = 1e-9

#: The closed form's verdict is the sign of its margin, and is found without the margin's two
#: arctan2 where the dots and crosses of the pair decide it (docs/method.md#fc-dots-crosses):
#: ``q sin(theta) - c cos(theta)`` outside ``+-VERDICT_GUARD (|q| + c)`` puts the angle at
#: least ~VERDICT_GUARD rad from theta, a thousand times the arctan2 path's rounding (a few
#: 1e-16 rad), so both say the same; inside the band the margin itself is computed.
VERDICT_GUARD = 1e-12

#: Decision threshold on a program's optimum t (force closure iff t* > TAU;
#: docs/method.md#oracles). Measured with Clarabel's default tolerances (1e-8) on pairs
#: placed 1e-7 to 1e-4 rad from the boundary: Solved non-closure pairs returned t up to 4.5e-9, closure
#: pairs at least 3.7e-8.
TAU = 1e-8

#: Half-angles (degrees) where the edge LP decides (docs/method.md#tau). Its t is a
#: coefficient of unit edge wrenches; a cone's two edges sum to 2 cos θ, so near 90 degrees
#: two coefficients grow together within the solver's residual: with Clarabel's 1e-8
#: tolerances it said closure on pairs 0.2-1.5 rad outside the cones from 88.5 degrees up
#: (1 of 36,000 at 88.5, 193 of 2,000 at 89.9, squeeze), none up to 88 (36,000 pairs a
#: third nearly antipodal, every mode). Below 30 degrees its threshold grows as
#: 1 / (2 sin θ) (closure.programs.decision_threshold), clean down to 0.05 (at 0.01 one
#: pair in 36,000 was still wrong). The top is 85, three degrees below the first wrong pair.
#: Outside, its pairs are NotSolved: undecided.
EDGE_LP_HALF_ANGLES: tuple[float, float] = (0.05, 85.0)

#: Sampled contacts within this fraction of the perimeter of a corner are moved that far off
#: it (counter-clockwise), so that no sampled contact has an undefined normal.
CORNER_CLEARANCE = 1e-7

#: Pairs per slice of the vectorised methods: measured best here for the dual test
#: (2^13 and 2^17 were 30% slower); bounds the memory in flight whatever the pair count.
DEFAULT_SLICE = 1 << 15

#: Past this many pairs a cross-check is refused up front (its message says the memory the
#: run would need: :data:`PAIR_BYTES_FAST` etc. per pair). It keeps 6 bytes a pair for
#: ``dual,closed_form`` (14 with epsilon; the indices, arc lengths and margins are computed
#: on demand), so the cap is about 2 GB for them and N = 9000 (8.1e7 pairs) about 1.1 GB.
MAX_PAIRS = 150_000_000

#: Free space required where an output (--out) goes, checked before the analysis: a sanity
#: margin that turns a full disk into a refusal before the work (a report is about 0.8 MB
#: per shape and angle, an audit record a few kB, so it is no guarantee: a disk that fills
#: during the work fails the write, which keeps the old output and ends in one line).
OUTPUT_MIN_FREE_BYTES = 512 << 10

#: An audit record is a few kB (20 disagreements kept); a record file larger than this is
#: damaged and is not read (a link to /dev/zero is not a regular file and is not read either).
MAX_RECORD_BYTES = 16 << 20
#: A previous output is checked file by file against its manifest before it is replaced: at
#: most this many entries are walked (a report holds tens), and a manifest (the marker file)
#: larger than this is not a dualgrasp manifest.
OUTPUT_MAX_FILES = 100_000
OUTPUT_MAX_MARKER_BYTES = 16 << 20
#: Bytes a cross-check keeps per pair: always (the closed form's verdict and degenerate flag,
#: the cause), per vectorised method (verdict, status, origin flag), per solver method
#: (verdict, float64 optimum, int16 status), and for epsilon (float64).
PAIR_BYTES_BASE = 3
PAIR_BYTES_FAST = 3
PAIR_BYTES_SOLVER = 11
PAIR_BYTES_EPSILON = 8

# ---- Input bounds (issue 14; README "Input bounds"). Each is checked before the work it
# bounds starts, and its message says what the input would cost and what the cap is.

#: Bytes of one input file (shape JSON/CSV, contact CSV, SVG, PNG, .npy): the largest file a
#: shape of MAX_VERTICES vertices needs is about 10 MB; past this the reading alone is slow.
MAX_FILE_BYTES = 64 * 1024 * 1024
#: Nesting of a JSON input: a shape is 3 levels deep; the decoder recurses once per level.
MAX_JSON_DEPTH = 64
#: Vertices of a polygon (straight edges of a file and flattened curves together): the
#: self-intersection sweep and every per-vertex array stay under a few hundred MB.
MAX_VERTICES = 200_000
#: SVG elements after ``<use>`` expansion (each ``<use>`` copies its target): svgelements
#: builds every copy, 60-130 us each (50,000 rects took 3.1 s; 22,223 nested copies 2.9 s), so
#: this caps the parse near the segment cap's ~13 s; seven levels of ten copies (10^7) are refused.
MAX_SVG_ELEMENTS = 100_000
#: Nesting of ``<use>`` references (a reference to a group holding references ...).
MAX_SVG_USE_DEPTH = 16
#: Path segments (coordinate pairs) of an SVG drawing after ``<use>`` expansion, counted before
#: svgelements parses them: it takes ~65 us and ~1.5 KB per segment (200,000: 13 s, 350 MB).
MAX_SVG_SEGMENTS = MAX_VERTICES
#: Pixels of a mask image or array, read from the header before decoding: the outline's
#: labelling and contour take ~40 bytes per pixel (12000 x 12000 took 5.3 GB), so this is ~0.7 GB.
MAX_MASK_PIXELS = 4096 * 4096
#: Bytes the arrays of one request may take (samples x bytes per sample, N x N maps): the
#: hostile suite runs under 2 GiB of address space, of which the imports take about 1 GiB.
MAX_WORK_BYTES = 512 * 1024 * 1024
#: SVG elements nested deeper than this are refused before parsing (svgelements recurses).
MAX_SVG_NESTING = 256
#: Bytes per sampled contact, measured peak (336 B on an ellipse) over the contacts and their
#: evaluation (s, p, n, the shape's temporaries): bounds ``n`` before anything is allocated.
CONTACT_BYTES = 400.0
#: Magnitude of any coordinate, length or axis: products of four lengths (cross products of
#: squared lengths, curvature) then stay below 1e200, far from the float overflow at 1.8e308,
#: and their squares' quotients above the underflow at 1e-308. Inputs outside are refused
#: (rescale the drawing: change its unit).
MAX_COORDINATE = 1e50
#: Smallest extent (largest side of the bounding box) of a shape, and smallest axis: the dual
#: construction places R at y_R = 5 and contacts within COINCIDENT_RTOL of that are coincident
#: (measured: a square of side 1e-6 cross-checks with 0 unexplained, one of 1e-8 does not).
MIN_EXTENT = 1e-6
#: Largest ratio of an ellipse's or superellipse's axes: the polar-angle arc-length table
#: resolves the curve up to this elongation (measured: superellipses of 1000:1 cross-check with
#: 0 unexplained pairs at n = 2, 4 and 100; 10^4:1 has unexplained pairs).
MAX_AXIS_RATIO = 1e3
#: Largest superellipse exponent n: |cos t|^n + |sin t|^n >= 2^(1 - n/2) stays normal (no
#: underflow) and the curvature near the axes (~n^2) stays resolvable by the table.
MAX_SUPERELLIPSE_N = 100.0
#: |y_R| (the base height) must lie in [1 / this, this]: the dual map sends lines at distance
#: ~y_R to points at ~1 / y_R, and their products must stay finite.
MAX_BASE_HEIGHT = 1e100


def check_base_height(value: Any, name: str = "base height y_R") -> float:
    """y_R as a float: finite, non-zero, with |y_R| in [1/MAX_BASE_HEIGHT, MAX_BASE_HEIGHT].

    Examples
    --------
    >>> check_base_height(5)
    5.0
    >>> check_base_height(1e-320)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: base height y_R must be 0 < |y_R| and within [1e-100, 1e+100] (the dual map takes 1 / y_R), got 1e-320
    """
    if isinstance(value, bool):
        raise InputError(f"{name} must be a number, got {value!r}")
    try:
        y = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    lo = 1.0 / MAX_BASE_HEIGHT
    if not (math.isfinite(y) and lo <= abs(y) <= MAX_BASE_HEIGHT):
        raise InputError(
            f"{name} must be 0 < |y_R| and within [{lo:g}, {MAX_BASE_HEIGHT:g}] "
            f"(the dual map takes 1 / y_R), got {value!r}"
        )
    return y


#: Sampled contacts must lie at least this many coincidence tolerances apart (COINCIDENT_RTOL
#: times |y_R|, the magnitude of the placed coordinates): closer, the dual construction calls
#: neighbours coincident and disagrees with the oracles (measured: a square of side 1e-8 at
#: 20 samples, 2e-9 apart, gave 88 unexplained pairs; side 1e-6, 1.3e-7 apart, none).
MIN_SPACING_TOLERANCES = 10.0


def check_spacing(perimeter: float, samples: int, base_height: float) -> None:
    """Refuse ``samples`` contacts on a contour of ``perimeter`` too close for the dual test at y_R.

    Examples
    --------
    >>> check_spacing(8.0, 200, 5.0)
    >>> check_spacing(4e-6, 1000, 5.0)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: 1000 samples on a perimeter of 4e-06 are 4e-09 apart, closer than the dual construction resolves at y_R = 5 (5e-08: 10 x 1e-09 x |y_R|); use fewer samples, a smaller --base-height, or another unit
    """
    spacing = perimeter / samples
    need = MIN_SPACING_TOLERANCES * COINCIDENT_RTOL * abs(base_height)
    if spacing < need:
        raise InputError(
            f"{samples} samples on a perimeter of {perimeter:g} are {spacing:g} apart, closer "
            f"than the dual construction resolves at y_R = {base_height:g} ({need:g}: "
            f"{MIN_SPACING_TOLERANCES:g} x {COINCIDENT_RTOL:g} x |y_R|); use fewer samples, a "
            "smaller --base-height, or another unit"
        )


def check_work(
    count: int, bytes_each: float, what: str, option: str = "--samples", unit: str = "samples"
) -> None:
    """Refuse ``count`` items of ``bytes_each`` bytes when they pass :data:`MAX_WORK_BYTES`.

    The message says how much memory the request would need, the cap and the largest count.

    Examples
    --------
    >>> check_work(1000, 400.0, "a GSI curve")
    >>> check_work(10**9, 400.0, "a GSI curve")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: --samples 1000000000: a GSI curve would need about 372.5 GB of memory (cap 512 MB: at most 1342177 samples)
    """
    need = float(count) * float(bytes_each)
    if need > MAX_WORK_BYTES:
        most = int(MAX_WORK_BYTES // bytes_each)
        raise InputError(
            f"{option} {count}: {what} would need about {format_bytes(need)} of memory "
            f"(cap {format_bytes(MAX_WORK_BYTES)}: at most {most} {unit})"
        )


def format_bytes(n: float) -> str:
    """A byte count in B, KB, MB, GB or TB (powers of 1024), 4 significant digits (so that a
    request just over a cap does not read as equal to it)."""
    for unit in ("B", "KB", "MB", "GB", "TB"):
        if n < 1024 or unit == "TB":
            return f"{n:.4g} {unit}"
        n /= 1024.0
    return f"{n:.4g} TB"  # pragma: no cover - the loop returns


#: Threads the vectorised numpy work may use by default. numpy releases the GIL in its
#: kernels, but past two threads the slices contend for memory bandwidth (measured on 2 and
#: 4 cores: no gain past 2); the solver paths use up to MAX_SOLVER_WORKERS.
MAX_WORKERS = 2
#: Clarabel threads (it releases the GIL while it solves; 4 measured no worse than 2).
MAX_SOLVER_WORKERS = 4
#: Lanes of the direct solver path: batch k is solved in lane k mod SOLVER_LANES, each lane
#: one reused solver working through its batches in order, whatever the number of threads
#: that run the lanes. A reused solver's last bits depend on the batches it solved before
#: (measured: t* of 5,000 3-D grasps differed from run to run on 2 threads when a thread
#: took whichever batch came next), so a fixed lane per batch makes every t* the same on 1,
#: 2 or 4 threads and on every run.
SOLVER_LANES = 4

# ---- n-contact grasps (dualgrasp.grasps; docs/method.md#n-contact) ---------------------
#: Contact models of a grasp: frictionless (force along the normal only), hard (point
#: contact with Coulomb friction), soft (3-D: hard plus a torsional moment |m| <= gamma f_n).
GRASP_CONTACTS: tuple[str, ...] = ("frictionless", "hard", "soft")
#: Rank of the grasp matrix G by SVD: rank-deficient iff sigma_min <= GRASP_RANK_RTOL *
#: sigma_max. G's columns are unit-scale wrenches (torques divided by rho), so sigma_max is
#: of order 1 and 1e-9 sits far above rounding (1e-15) and far below any real grasp.
GRASP_RANK_RTOL = 1e-9
#: Grasps with sigma_min / sigma_max below this are "near rank-deficient": the SVD's tolerance
#: and qhull's precision may then judge the rank differently (cause ``rank``, section 13).
GRASP_RANK_BAND = 1e-6
#: Boundary band of the n-contact oracles, in units of their own value (t* of the programs
#: with sum f_n <= 1, the hull's facet distance, the closed form's angular margin in rad):
#: a grasp whose deciding value is within it of 0 is ``boundary`` (section 13).
GRASP_BAND = 1e-6
#: Decision threshold on the hull's facet distance (qhull's own precision is ~1e-13 here).
GRASP_HULL_TOL = 1e-10
#: Edges of a friction pyramid when the user names none (k = 8, the usual default of grasp
#: planners such as GraspIt! and Dex-Net).
GRASP_PYRAMID_EDGES = 8
#: |det[d, n1, n2]| (unit vectors) below this counts as coplanar: the two-soft-contact line
#: test is then exact (docs/method.md#n-contact-oracles), otherwise the closed form says n/a.
GRASP_COPLANAR_RTOL = 1e-9
#: The span closed form (docs/method.md#closed-form-span): a cross product of two unit edge
#: wrenches shorter than this is a parallel pair (no candidate plane); and grasps per block of
#: its (pairs x edges) table, about 1.8 kB a grasp at 8 edges.
GRASP_SPAN_PARALLEL = 1e-12
GRASP_SPAN_CHUNK = 16384
#: Torsional friction gamma of soft contacts when the input gives none, as a fraction of
#: the grasp's torque scale rho.
GRASP_SOFT_GAMMA_REL = 0.1
#: Random probe grasps an audited n-contact method answers beside the user's
#: (dualgrasp.diagnosis.grasps; ``check --grasps --probes N``).
GRASP_PROBES = 1500
#: The L-infinity epsilon's Minkowski sum has (k + 1)^n points: computed only for n <= this.
GRASP_LINF_MAX_CONTACTS = 4
#: Grasps per block-diagonal Clarabel solve. A batch iterates as long as its hardest grasp
#: (one 3-D grasp at n = 3 takes 7 iterations on average, a batch of 64 takes 13), so small
#: batches win: measured 4 to 16 best, 64 and up 20-40% slower.
GRASP_SOLVER_BATCH = 16
#: Contact pairs per block-diagonal Clarabel solve of the planar LP / SOCP (closure.solve_pairs),
#: for the same reason: on 20,000 pairs of the paper's quadrangle (one thread) 16 gave LP 46k
#: and SOCP 42k pairs/s against 38k and 36k with 100, 10-32 within 5%; verdicts identical.
PAIR_SOLVER_BATCH = 16
#: Bounds of a grasp file (``check --grasps``; README "Input bounds"). The file is read only
#: if it is a regular file of at most GRASP_MAX_FILE_BYTES (JSON of that size decodes to about
#: 200 MB of Python objects). The hull oracle's cost grows faster than linearly in a grasp's
#: contacts (3-D, k = 8: n = 200 took 7.5 s and 445 MB, n = 1000 150 s and 4.7 GB), so a grasp
#: has at most GRASP_MAX_GRASP_CONTACTS; a file at most GRASP_MAX_CONTACTS in all (about 5 ms
#: per 3-contact grasp: the cap is minutes, never hours). Pyramids have at most
#: GRASP_MAX_PYRAMID_EDGES edges (their cost is that of K times the contacts), and friction
#: coefficients at most GRASP_MAX_MU (a half-angle of 90 - 6e-11 deg; mu = 1e308 overflows).
GRASP_MAX_FILE_BYTES = 16 * 1024 * 1024
GRASP_MAX_GRASP_CONTACTS = 200
GRASP_MAX_CONTACTS = 200_000
GRASP_MAX_PYRAMID_EDGES = 64
GRASP_MAX_MU = 1e12

# ---- meshes and parallel-jaw grasps (dualgrasp.mesh; docs/method.md#meshes) ----------
#: Mesh files read through trimesh, by suffix.
MESH_SUFFIXES: tuple[str, ...] = (".obj", ".stl", ".ply", ".off", ".glb")
#: Significant digits of every float a report's ``summary.json`` holds (issue 30): its
#: numbers are rounded once, where it is written, so that the last bits a CPU's BLAS or libm
#: kernels give (OpenBLAS picks its kernels by CPU: OPENBLAS_CORETYPE=Nehalem changed 15
#: numbers of the demo's summary, all past the 12th digit) never reach the bytes. The report
#: shows 4; the figures' data, the GSI curves, keep 8.
REPORT_DIGITS = 8
#: Two values of a measure within this relative distance of each other are a tie when a
#: report picks "the best pair" by it; the first pair in the sampling order wins. Without it
#: the demo's choice by robust probability (several pairs at P = 1 - 2.4e-8 to 1e-15 apart)
#: followed the CPU's rounding (the pair at s = 9.18 on one kernel, 8.21 on another).
TIE_RTOL = 1e-9
#: A report states a quadrature's error bound rounded up to two digits and at least this:
#: below it the estimate is the quadrature's own rounding, which differs between CPUs.
QUADRATURE_ERROR_FLOOR = 1e-12
#: A mesh file larger than this is refused before parsing (trimesh holds it all in memory).
MESH_MAX_BYTES = 64 * 1024 * 1024
#: Triangles and vertices a mesh file may declare, counted from its header or its lines
#: before trimesh builds anything (measured: `mesh info` on a 327,680-face icosphere STL took
#: 7.8 s and 434 MB; 1.34 M faces took 4.1 GB). A section and the ray casts scale with them.
MESH_MAX_FACES = 400_000
MESH_MAX_VERTICES = 400_000
#: Parallel-jaw grasps sampled per object when the user gives no number.
MESH_GRASPS = 200
#: The friction coefficient of the antipodal sampler's cone (Dex-Net style): the widest cone
#: audited, so that one grasp set serves every angle.
MESH_SAMPLING_MU = 0.8
#: Most grasps ``mesh sample|check|report|audit --grasps`` take (about 2.5 ms and a few KB
#: a grasp on the box: the cap is about two minutes, not the hours --grasps 10^9 would be).
MESH_MAX_GRASPS = 50_000
#: A mesh audit record holds each grasp (about 600 bytes): the largest a record of
#: MESH_MAX_GRASPS grasps can be, and a bit; a larger record file is damaged and not read.
MESH_MAX_RECORD_BYTES = MESH_MAX_GRASPS * 1024 + (1 << 20)
#: Seed of the grasp samplers when the user gives none (runs are reproducible by default).
MESH_SEED = 0
#: A jaw contact lies on a section contour when it is within this fraction of the mesh's
#: bounding-box diagonal of it (trimesh's section and the ray hit round independently).
MESH_ON_CONTOUR_RTOL = 1e-6
#: The walk's certificate that a section's one loop is plainly a valid contour
#: (dualgrasp.mesh.walk): segments that are not neighbours keep this fraction of the
#: section's size apart, neighbours do not turn back within this sine, the area exceeds this
#: fraction of the squared extent, and lengths keep this relative margin from the contact
#: tolerance. Each is far from the polygon path's own tolerances (1e-12), so a certified
#: loop is one that path accepts unchanged.
MESH_CERT_GAP_RTOL = 1e-9
MESH_CERT_REVERSAL_SIN = 1e-6
MESH_CERT_AREA_RTOL = 1e-6
MESH_CERT_TOL_MARGIN = 1e-6
#: A jaw grasp's closing axis and plane normal must be perpendicular to this cosine.
MESH_PERP_TOL = 1e-6
#: A 3-D contact normal whose part in the closing plane is shorter than this has no in-plane
#: direction (the slice cannot place that contact's cone).
MESH_IN_PLANE_MIN = 1e-9
#: The 3-D oracles of dualgrasp.grasps run on every jaw grasp (soft contacts; gamma and k
#: are that package's GRASP_SOFT_GAMMA_REL and GRASP_PYRAMID_EDGES; its hull is left out:
#: 30 times slower than the SOCP for the same verdicts up to linearisation).
MESH_ORACLES: tuple[str, ...] = ("socp", "lp", "closed_form")

# ---- robustness: contact regions, robust probability, the comparison (issue 18; ------
# ---- dualgrasp.robustness, docs/method.md#robustness) --------------------------------
#: Contact slide noise of the comparison: sigma = this fraction of the shape's perimeter.
ROBUST_SIGMA_FRACTION = 0.01
#: Monte Carlo draws per pair in the comparison (standard error <= 0.5/sqrt(n) = 0.031).
ROBUST_DRAWS = 256
#: Two boundary lines of a force-closure polygon whose 2x2 determinant is under this times
#: their largest entry squared are parallel: they meet in no vertex (the rows are
#: normalised, so this is an angle in radians). A kink below it is not a corner: the area it
#: could add is under 1e-12 relative (verification/README.md, robustness survivors).
ROBUST_PARALLEL_DET = 1e-14
#: Vertices of a force-closure polygon closer than this (relative to its largest offset)
#: are one vertex.
ROBUST_VERTEX_MERGE = 1e-9
#: Contacts sampled per shape in the comparison (N (N - 1) ordered pairs).
COMPARE_SAMPLES = 40
#: Force-closure map resolution factor for smooth shapes: the map has this many grid
#: points per compared contact (regions then come with a bound of about one grid step).
COMPARE_MAP_FACTOR = 4
#: Polygons with more vertices than this (flattened curves from SVG or masks) get their
#: regions from the map too, across corners: exact regions stop at the contacts' own edges,
#: which on a flattened curve are a fraction of the grasp's real tolerance.
COMPARE_EXACT_MAX_VERTICES = 32
#: Bootstrap resamples of the comparison's confidence intervals, and their level.
BOOTSTRAP_RESAMPLES = 2000
CONFIDENCE_LEVEL = 0.95
#: Tasks (shape and angle) a comparison needs before its headline calls one score better
#: than another: a bootstrap over fewer resamples too few distinct sets (one task: an
#: interval of zero width), and its interval is no evidence.
COMPARE_MIN_TASKS = 5
#: Seed of the comparison's Monte Carlo draws, bootstrap and random corpus.
COMPARE_SEED = 0
#: Bounds of ``compare`` (README "Input bounds"), checked before any shape is made: shapes of
#: a ``random:COUNT`` item (each task takes about a second at the default --samples), Monte
#: Carlo draws per pair (a chunk row of the draws takes about 64 bytes a draw; 10^6 draws give
#: a standard error below 5e-4), the map factor (the smooth map has (samples x K)^2 cells),
#: and the friction spread (--mu-sd 1e308 overflows the draws).
COMPARE_MAX_RANDOM = 10_000
COMPARE_MAX_DRAWS = 1_000_000
COMPARE_MAX_MAP_FACTOR = 64
COMPARE_MAX_MU_SD = 1e3
#: Bytes a compared pair (every score and target, about 8 doubles) or a map cell holds:
#: --samples and --map-factor are checked against MAX_WORK_BYTES with it.
COMPARE_PAIR_BYTES = 64
#: Gauss-Legendre nodes per piece of the exact polygon probability (checked against half).
GAUSS_NODES = 64
#: Points of the tabulated contour that smooth shapes are evaluated from in Monte Carlo
#: (linear interpolation; error ~ (perimeter/points)^2 * curvature / 8, reported).
CONTOUR_TABLE_POINTS = 1 << 15
#: Pairs per slice of the vectorised Monte Carlo kernel (bounded temporaries).
MC_CHUNK = 1 << 20


def check_mode(mode: Any) -> str:
    """``mode`` if it is one of :data:`MODES`.

    Examples
    --------
    >>> check_mode("pinch")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: mode must be one of 'any', 'squeeze', 'spread'; got 'pinch'
    """
    if not isinstance(mode, str) or mode not in MODES:
        raise InputError(f"mode must be one of 'any', 'squeeze', 'spread'; got {mode!r}")
    return mode


def check_band(band: Any, name: str = "band") -> float:
    """The boundary band half-width, radians: a finite number >= 0 (``name`` in the
    message: the same rule holds any angle by which a test is widened)."""
    try:
        value = float(band)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a finite number >= 0, got {band!r}") from None
    if not (math.isfinite(value) and value >= 0):
        raise InputError(f"{name} must be a finite number >= 0, got {band!r}")
    return value


def check_positive_int(value: Any, name: str) -> int:
    """``value`` as an int >= 1 (bools refused)."""
    if isinstance(value, bool) or not hasattr(value, "__index__") or int(value) < 1:
        raise InputError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


#: Seconds a client waits for a distributed scheduler given by address before the run is
#: refused (nothing has been written by then).
DASK_CONNECT_TIMEOUT_S = 20.0


def available_cores() -> int:
    """The cores this process may run on (its affinity mask, not the machine's count)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux (tests/test_work_bounds.py takes this way)
        return os.cpu_count() or 1


def cap_workers(requested: int) -> int:
    """Local worker processes for ``requested``: at most the cores this process may run on.

    The work is CPU-bound: more processes than cores only cost memory (a worker is about
    100 MB) and start-up (``--workers 1000000`` took 1 GB and was still starting after
    150 s). Callers say so when they cap (:func:`dualgrasp.cli._common.workers_option`).

    Examples
    --------
    >>> cap_workers(1)
    1
    >>> cap_workers(10**11) == available_cores()
    True
    """
    return max(1, min(int(requested), available_cores()))


def default_workers(cap: int = MAX_WORKERS) -> int:
    """Threads or processes for parallel work: the cores available, at most ``cap``."""
    return max(1, min(cap, available_cores()))


#: Elements (of all the arrays passed, in all the calls) up to which a compiled kernel runs as
#: plain Python in a process before numba compiles it (dualgrasp._jit): below it, a small job
#: pays neither numba's import (0.3 s, 100 MB) nor reading compiled code back (about 0.09 s a
#: kernel). Interpreted, a kernel costs 5-9 us an element, so past about 15,000 elements
#: reading it back would have been cheaper; the budget is twice that, so that the paper's
#: example (`dualgrasp gsi paper-quadrangle --angle 30`, busiest kernel 26,700 elements, 13
#: kernels in 0.3 s interpreted against 1.2 s for numba's import and its cache) never
#: imports numba, and a kernel wastes at most about 0.2 s before it is compiled.
KERNEL_INTERPRET_WORK = 30_000


# ---- Work bounds (issue 27; README "Input bounds"): time bounds where the size bounds above
# do not imply them. Each is a count taken cheaply before the work it bounds (no number
# converted, no edge pair tested, no contour traced), set so that the worst input just under it
# finishes in a few seconds (measured with /usr/bin/time -v on 2 loaded cores; CPU seconds of
# the whole command, about 2.5 of them the imports and numba's start).
#: Pairs of edges the self-intersection check of a polygon may sweep: those whose extents
#: overlap along the axis of fewer (x or y), counted in O(m log m). Long edges side by side
#: make them grow as m^2 (a 200,000-vertex zigzag had 2e10 along x and took minutes; it has
#: 5e5 along y and now takes 1 s); a square spiral or a zigzag at 45 degrees has m^2 / 4 along
#: both. At 3e7, `info` on a 45-degree zigzag of 16,005 vertices (every pair reaching the
#: predicate, ~70 ns each) took 5.0 s and 171 MB, a spiral of 10,955 vertices 2.8 s.
MAX_CROSSING_PAIRS = 30_000_000
#: Values (numbers, strings, arrays, objects) of a JSON shape file, bounded by its commas and
#: opening brackets before it is decoded: decoding makes an object of each (a 60 MB file of
#: 10^7 vertices took GBs before the vertex cap could be checked), a polygon is 3 per vertex.
#: Just under, 266,665 vertices of 60-digit numbers (34 MB) were decoded and refused by
#: MAX_VERTICES in 2.9 s and 236 MB.
MAX_JSON_VALUES = 4 * MAX_VERTICES
#: Lines of a CSV shape file (comments and blank lines too), counted from its line breaks
#: before it is split into a string per line (a 60 MB file of 6 x 10^6 lines took ~700 MB).
#: Just under, 400,000 lines (61 MB, 3 vertices after the comments) took 3.1 s and 219 MB.
MAX_CSV_LINES = 2 * MAX_VERTICES
#: Contact pairs of a contact file (``check --contacts``): every line after the header
#: counts, counted from the line breaks before any is split or converted (3 x 10^6 pairs,
#: 51 MB, took 2.1 GB; each pair costs ~0.15 ms of the default methods' solvers). Just under,
#: 20,000 pairs took 6.3 s and 191 MB (about the default `check SHAPE`, 39,800 pairs: 5.8 s),
#: with 170 extra columns (64 MB) 8.7 s and 216 MB; ``--json`` adds epsilon, ~3 times that.
MAX_CONTACT_PAIRS = 20_000
#: Cells of 2 x 2 pixels the chosen component's contours cross (its outline and its holes),
#: counted on the image before tracing: skimage joins the marching-squares segments in Python
#: (~10 us a cell, more on long contours), so 4096 x 4096 noise or a checkerboard (1.4e7 and
#: 1.7e7 cells) ran for minutes and took GBs. A disk of radius 2,000 px crosses 16,000. Just
#: under, noise, a checkerboard and 2,000 one-pixel teeth took 5.0, 5.6 and 5.8 s and ~750 MB
#: in a 4096 x 4096 image, which alone takes 4.1 s and 700 MB (MAX_MASK_PIXELS).
MAX_MASK_CONTOUR_CELLS = 100_000
# (end of the work bounds of issue 27)

# ---- the minimal friction coefficient mu* (issue 29; dualgrasp.grasps.min_mu,
# docs/method.md#min-mu) ------------------------------------------------------------------
#: Relative width at which the bisection on mu stops: (upper - lower) <= MIN_MU_RTOL * upper.
#: 25 rounds from [MIN_MU_FLOOR, MIN_MU_MAX] (each one batched SOCP over the open grasps).
#: The solver resolves mu* to about 1e-6 (the band below): on 1,000 random 3-D soft grasps
#: rtol = 1e-6 left 30% of the brackets wider ("solver resolution"), 1e-5 left 0.7%.
MIN_MU_RTOL = 1e-5
#: The largest mu tried: a grasp not force closure here has mu* = inf, "no closure up to the
#: cap" (a half-angle of 89.994 deg; the cone is nearly the half-space f_n > 0).
MIN_MU_MAX = 1e4
#: The smallest mu bisected to: closure there and not at mu = 0 gives the bracket [0, upper]
#: with upper <= MIN_MU_FLOOR (1 + rtol), "below the floor". The SOCP's t* is at most mu / n,
#: so far below the floor no verdict clears the solver's accuracy.
MIN_MU_FLOOR = 1e-6
#: The band of the SOCP's optimum in which a bisection step is no verdict: |t*| <=
#: MIN_MU_BAND * max(1, mu). Clarabel's t* is biased up by 2e-9 at mu ~ 0.5 and 1.2e-8 at
#: mu = 300 (the off-midpoint triangle at its threshold), so only t* > band certifies closure
#: and only t* < -band (or PrimalInfeasible) certifies none; steps in the band are kept as
#: such and the bracket around them narrowed from both sides ("solver resolution"). Twice
#: TAU: a closure step at ``upper`` then stays above TAU, the oracles' verdict, at every larger
#: mu despite the solver's error (with band = TAU a scan found t* = 9.7e-9 at 1.0001 upper).
MIN_MU_BAND = 2e-8
#: Batched SOCP rounds at most (the bracket is then reported as reached, "max rounds").
MIN_MU_MAX_ROUNDS = 100
#: Grasps per Clarabel solve in the bisection: 1, each grasp's program alone. A block-diagonal
#: batch stops on the whole block's gap, and a grasp far from closure has t* down to -4e8
#: (two contacts, sum f_n = 1 reached with opposite normal forces), so a batch of 16 gave the
#: other grasps' t* wrong by up to 3e-3 at mu = 0.4 and 2 at mu = 1e4 (Solved; 3-D soft
#: pairs), against 3e-9 alone, at about the same speed. Alone, a grasp's mu* does not depend
#: on the other grasps of the file.
MIN_MU_SOLVER_BATCH = 1
#: Clarabel's tolerances that confirm each bisected ``upper`` (a fresh solver per grasp), 1000
#: times tighter than its defaults (1e-8). Where the best internal force has a contact at the
#: apex of its cone, t*(mu) has a plateau at 0, and the defaults returned t* = 1.1e-7 >
#: MIN_MU_BAND there ("closure", wrongly: t* = 2.6e-12 with these; a 3-D 3-contact grasp of the
#: 10,000-grasp scan). Not used for every step: they leave 2% more steps AlmostSolved, and a
#: solver reused with its data updated in place then answers by the grasps solved before.
MIN_MU_SOLVER_SETTINGS = {
    "tol_gap_abs": 1e-11,
    "tol_gap_rel": 1e-11,
    "tol_feas": 1e-11,
    "tol_ktratio": 1e-9,
}

# ---- benchmark scores (issue 29; dualgrasp.diagnosis.scores, docs/method.md#scores) --------
#: GraspNet-1Billion's friction list (graspnetAPI ``eval_utils``: ``fc_list``), tried from the
#: largest down: a grasp's score is the smallest entry at which its closure test still says yes
#: before the first no, -1 when it fails at the first (docs/method.md#scores).
GRASPNET_FRICTION: tuple[float, ...] = (1.2, 1.0, 0.8, 0.6, 0.4, 0.2)
#: A list entry within this relative distance of a closed-form threshold (mu* or a line
#: test's tan a) is *on* it: the exact (open) cone says no there, a closed cone yes. The
#: closed forms are exact to a few ulp; an entry typed as 0.4 and a tan a computed as
#: 0.4000000000000001 are the same friction.
SCORE_BOUNDARY_RTOL = 1e-9
#: Dex-Net's soft-finger radius (``finger_radius = 0.005`` m in ``grasp_matrix``): the
#: ``torsion-model`` reference takes the torsion limit pi r^2 mu of Dex-Net's grasp matrix as
#: gamma, against the stated gamma of the exact reference.
DEXNET_FINGER_RADIUS = 0.005
#: Share of the score differences a pattern (or a combination) must reproduce to be named.
SCORE_MATCH = 0.99
#: The contact model of the exact scores when neither the file nor ``--contact`` states one:
#: the two-finger benchmarks state soft fingers (GraspNet's ``soft_fingers = 1``); in the plane
#: a contact has no torsion, so 2-D grasps are hard.
SCORE_CONTACT: dict[int, str] = {2: "hard", 3: "soft"}
#: Entries of a friction list at most: each is one call of the user's test per grasp (and,
#: where the closed forms leave a difference, one program per reference).
SCORE_MAX_ENTRIES = 100
#: A score audit's record per object holds each grasp's contacts, mu* and bracket (about 500
#: bytes) and per scorer its two scores and slips (about 60 bytes): the largest record of
#: MESH_MAX_GRASPS grasps and a few scorers, and a bit.
MESH_SCORE_RECORD_BYTES = MESH_MAX_GRASPS * 4096 + (1 << 20)


# ---- Tolerances of the geometry, the meshes and the diagnosis (moved here so that every
# tolerance and default has one place; each module imports its own under its old name).

#: Relative tolerance: a point within ``RTOL * scale`` of a line is on it, ``scale`` the
#: largest coordinate of the points compared.
SEGMENT_RTOL = 1e-12

#: Relative distance within which sqrt(x^2 + y^2) * tol cannot be trusted to stand for
#: libm's hypot(x, y) * tol: 16 ulp (both are within 2 ulp of the true length, and each
#: product adds half an ulp).
HYPOT_FILTER_BAND = 16 * 2.0**-53

#: Corners within this fraction of the perimeter below it are the corner at s = 0.
CORNER_WRAP_RTOL = 1e-12

#: A shape's size must be at least this fraction of its distance from the origin: below, its
#: points differ only in their last digits, and contacts 1e-9 of the coordinates apart are
#: coincident (config.COINCIDENT_RTOL): 1e-6 keeps 1000 distinguishable steps across it.
SHAPE_RESOLVABLE = 1e-6

#: Faces whose area is below this fraction of the squared bounding-box diagonal are
#: degenerate: their normal is rounding noise.
MESH_DEGENERATE_FACE_RTOL = 1e-12

#: Share of the disagreements the named pattern(s) must explain.
DIAGNOSIS_EXPLAIN_MIN = 0.99

#: Share of a pattern's own predicted disagreements the method must have, for the patterns
#: that ``diagnosis.patterns.COVERAGE_MIN`` does not name.
DIAGNOSIS_COVERAGE_MIN = 0.9

#: Predicted margins closer to 0 than this are left open on the probes too: a flawed cone
#: may pass exactly through a probe (half-angle-as-full and the probes at θ/2), and then
#: rounding decides, as it does for a closed cone on the edge probes.
DIAGNOSIS_ROUNDING = 1e-9

#: Relative slack of the widening test: two misses at the same depth (up to rounding) in
#: two groups, one accepted and one rejected, do not make a tolerance inconsistent.
DIAGNOSIS_SAME_DEPTH = 1e-6

#: A pattern is offered as the closest (the hint of ``unexplained``) when the method has at
#: least this share of the disagreements it predicts, if any pattern has.
DIAGNOSIS_HINT_COVERAGE = 0.25

#: Probe margins closer to 0 than this are the exact zeros they were built to be.
PROBE_SNAP = 1e-12

#: A reference "explains" a method that agrees with it on this share of the clear grasps.
GRASP_DIAGNOSIS_MATCH = 0.995

#: Share of the disagreements with the exact cones a best-fitting pyramid must explain.
GRASP_PYRAMID_EXPLAINS = 0.5
#: Grasps an audited code must accept against the exact cones (outside the band) before a
#: wrench-hull pattern (closed-hull, rank-blind, free-torsion, a line test) is named: each
#: of them gains grasps, and a code that only refuses would otherwise fit a tolerance below
#: every distance.
GRASP_HULL_MIN_GAINS = 3

#: Fact 1 counts touching segments (B and D of Fig. 2) as intersecting; rounding of the
#: angles must not turn a touching pair into a miss (radians).
GSI_ANGLE_TOL = 1e-12

#: One-sided limits at a corner are taken this far (times the perimeter) off it.
GSI_CORNER_SIDE = 1e-10

#: A GSI difference across a corner above this counts as a jump (within a smooth piece
#: two points CORNER_SIDE apart differ by far less).
GSI_JUMP_TOL = 1e-7

#: Section ends closer than this (times the perimeter) to a corner are that corner.
GSI_SNAP = 1e-9

#: The optimum's bracket is narrowed to this fraction of the perimeter.
GSI_ZOOM_XATOL = 1e-12

#: Points per round of the optimum's bracket search (dual.gsi.curve._zoom_maximum): the
#: bracket shrinks (17 - 1) / 2 = 8 times a round.
GSI_ZOOM_POINTS = 17

#: Samples of a GSI curve by default. The sections and the OGP are refined on the
#: continuous contour, so this only has to resolve features (a section narrower than a step
#: can hide).
GSI_CURVE_SAMPLES = 2000

#: Contacts of an all-pairs GSI map by default (N (N - 1) ordered pairs).
GSI_MAP_SAMPLES = 400

#: Halvings of a sample step that refine a section's end: 2^-48 of a step is below the
#: snap tolerance GSI_SNAP for any curve of fewer than 10^5 samples.
GSI_BISECTIONS = 48

#: The best local maxima of the samples (at most this many) from which the OGP is refined.
GSI_OPTIMUM_CANDIDATES = 8

#: Of the other smooth pieces between a candidate's two neighbouring samples (a fine
#: polygon's edges no sample falls on), the OGP is searched on at most this many, the best
#: by the GSI at their middles.
GSI_ZOOM_PIECES = 16

#: Default flattening tolerance, as a fraction of the chosen outline's bounding-box diagonal.
SVG_RELATIVE_TOLERANCE = 1e-4

#: Default Douglas-Peucker tolerance, in pixels, for a two-valued mask.
MASK_TOLERANCE_PX_BINARY = 1.0

#: Default Douglas-Peucker tolerance, in pixels, for a grey-level mask.
MASK_TOLERANCE_PX_GREY = 0.5

#: ``outline="auto"`` makes a smooth spline when no Douglas-Peucker vertex turns by this
#: much (degrees), and a polygon otherwise.
MASK_SMOOTH_TURN_DEG = 40.0

#: A homologous cone is translated when a line through the origin is within this angle
#: (radians) of it, so no edge line's image is near infinity.
DUAL_ORIGIN_TRIGGER = 1e-3

#: Angular clearance the translation aims for beyond the cone's edge (radians).
DUAL_ORIGIN_TARGET = 0.05


# ======================================================================================
# The checker's own thresholds (dualgrasp.verify): where the campaign calls an independent
# answer a tie and leaves it out (docs/method.md#verify-beyond-pairs).
# ======================================================================================

#: The independent positive-span LP's |s*| below this is a tie (s* is of order 1e-2 to 1 on
#: the random grasps).
VERIFY_SPAN_TIE = 1e-7
#: The bracket of the exact cone: inscribed and circumscribed pyramids of this many edges.
VERIFY_BRACKET_EDGES = 64
#: Programs' t* within this of 0 are ties of the invariants (their rounding decides).
VERIFY_T_TIE = 1e-6
#: Ray hits closer than this (barycentric) to a triangle's edge, or a corner, are left out.
VERIFY_MESH_EDGE_TOL = 1e-6
#: Hand sections of several boxes: a plane within this of a box's vertex, or an overlap
#: within it of empty, is a tie.
VERIFY_MESH_SECTION_TIE = 1e-9
#: Monte Carlo against a closed form: within this many standard errors.
VERIFY_MC_SE_LIMIT = 4.5
