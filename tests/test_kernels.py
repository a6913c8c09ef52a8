"""The compiled kernels (issue 19) give the values of the numpy code they replaced, bit for bit.

Each reference below is the numpy expression the library used before its kernel, kept here
as an independent statement of the formula: the kernel must agree with it on every bit of
every output, on random, grid (ties, collinear, coincident), near-tie and NaN inputs. The
fused paths must agree with the chains of array steps they fuse: ``verdict_margins`` with
``nguyen_margins``, and the dual tests (one per-pair implementation, ``_back1`` and
``_projective1``, for the verdicts and the detail alike) with the paper's steps run one by one
(``place``, ``solve_translation``, ``cone_segment``, ``segments_intersect``), every field.
"""

from __future__ import annotations

import importlib
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dualgrasp import _jit
from dualgrasp.dual import construction as dual
from dualgrasp.dual import steps
from dualgrasp.geometry import contacts, shapes
from dualgrasp.geometry import segments as seg
from dualgrasp.geometry.pairs import coincident

cf = importlib.import_module("dualgrasp.closure.closed_form")
cv = importlib.import_module("dualgrasp.closure.fused")


@pytest.fixture(autouse=True)
def compiled_kernels(monkeypatch: pytest.MonkeyPatch) -> None:
    """These references check the compiled code: compile on the first call, whatever the size
    (small calls would otherwise run interpreted; tests/test_jit.py checks that the two agree)."""
    monkeypatch.setenv("DUALGRASP_JIT", "always")


def same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal bit for bit, NaN where NaN, and the same sign of zero."""
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype.kind != "f":
        return a.shape == b.shape and bool(np.array_equal(a, b))
    return a.shape == b.shape and bool(np.all((a == b) & (np.signbit(a) == np.signbit(b)) | (np.isnan(a) & np.isnan(b))))  # fmt: skip


# ----------------------------------------------------------------------------------------
# References: the numpy formulas before the kernels.
# ----------------------------------------------------------------------------------------


def ref_segments_intersect(a1, a2, b1, b2, rtol=seg.RTOL, with_point=True):
    ax, ay, a2x, a2y = a1[:, 0], a1[:, 1], a2[:, 0], a2[:, 1]
    bx, by, b2x, b2y = b1[:, 0], b1[:, 1], b2[:, 0], b2[:, 1]
    eax, eay, ebx, eby = a2x - ax, a2y - ay, b2x - bx, b2y - by
    wx, wy = bx - ax, by - ay
    scale = np.abs(ax)
    for v in (ay, a2x, a2y, bx, by, b2x, b2y):
        scale = np.maximum(scale, np.abs(v))
    tol = rtol * scale
    za, zb = np.hypot(eax, eay) * tol, np.hypot(ebx, eby) * tol
    o1 = eax * wy - eay * wx
    o2 = eax * (wy + eby) - eay * (wx + ebx)
    o3 = ebx * (-wy) - eby * (-wx)
    o4 = ebx * (eay - wy) - eby * (eax - wx)
    hit = np.ones(len(ax), dtype=bool)
    for lo1, hi1, lo2, hi2 in ((ax, a2x, bx, b2x), (bx, b2x, ax, a2x), (ay, a2y, by, b2y), (by, b2y, ay, a2y)):  # fmt: skip
        hit &= np.minimum(lo1, hi1) <= np.maximum(lo2, hi2) + tol
    for p, q, z in ((o1, o2, za), (o3, o4, zb)):
        hit &= ~(((p > z) & (q > z)) | ((p < -z) & (q < -z)))
    collinear = (np.abs(o1) <= za) & (np.abs(o2) <= za) & (np.abs(o3) <= zb) & (np.abs(o4) <= zb)
    point = np.full((len(ax), 2), np.nan)
    k = np.flatnonzero(hit & ~collinear)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.clip((wx[k] * eby[k] - wy[k] * ebx[k]) / (eax[k] * eby[k] - eay[k] * ebx[k]), 0.0, 1.0)  # fmt: skip
    point[k, 0], point[k, 1] = ax[k] + u * eax[k], ay[k] + u * eay[k]
    # two points (both segments of zero length): no line to project on; they meet where the
    # bounding boxes' test says (docs/method.md#fact-1-tolerances)
    longer_all = np.hypot(eax, eay) >= np.hypot(ebx, eby)
    pts = (
        collinear
        & (np.where(longer_all, eax, ebx) == 0.0)
        & (np.where(longer_all, eay, eby) == 0.0)
    )
    point[pts & hit] = np.stack([ax, ay], 1)[pts & hit]
    c = np.flatnonzero(collinear & ~pts)
    longer_a = np.hypot(eax[c], eay[c]) >= np.hypot(ebx[c], eby[c])
    dx, dy = np.where(longer_a, eax[c], ebx[c]), np.where(longer_a, eay[c], eby[c])
    norm = np.maximum(np.hypot(dx, dy), 1e-300)
    dx, dy = dx / norm, dy / norm
    pa1, pa2 = ax[c] * dx + ay[c] * dy, a2x[c] * dx + a2y[c] * dy
    pb1, pb2 = bx[c] * dx + by[c] * dy, b2x[c] * dx + b2y[c] * dy
    lo_a, hi_a, lo_b, hi_b = np.minimum(pa1, pa2), np.maximum(pa1, pa2), np.minimum(pb1, pb2), np.maximum(pb1, pb2)  # fmt: skip
    overlap = (lo_a <= hi_b + tol[c]) & (lo_b <= hi_a + tol[c])
    hit[c] = overlap
    mid = 0.5 * (np.maximum(lo_a, lo_b) + np.minimum(hi_a, hi_b)) - pa1
    point[c, 0] = np.where(overlap, ax[c] + mid * dx, np.nan)
    point[c, 1] = np.where(overlap, ay[c] + mid * dy, np.nan)
    return hit, (point + 0.0 if with_point else None)


def ref_coincident(p1, p2, rho=None):
    from dualgrasp.config import COINCIDENT_RTOL

    dx, dy = p2[:, 0] - p1[:, 0], p2[:, 1] - p1[:, 1]
    scale = np.maximum(np.maximum(np.abs(p1[:, 0]), np.abs(p1[:, 1])), np.maximum(np.abs(p2[:, 0]), np.abs(p2[:, 1])))  # fmt: skip
    if rho is not None:
        scale = np.maximum(scale, rho)
    return dx * dx + dy * dy <= (COINCIDENT_RTOL * scale) ** 2


def ref_all_pairs(n, start=0, stop=None):
    total = n * (n - 1)
    stop = total if stop is None else min(stop, total)
    i, r = np.divmod(np.arange(start, stop, dtype=np.intp), max(n - 1, 1))
    return i, r + (r >= i)


def ref_place(pb, nb, po, no, y_r):
    c, s = nb[:, 0], nb[:, 1]
    dx, dy = po[:, 0] - pb[:, 0], po[:, 1] - pb[:, 1]
    P = np.stack([c * dx + s * dy, c * dy - s * dx + y_r], 1) + 0.0
    nP = np.stack([c * no[:, 0] + s * no[:, 1], c * no[:, 1] - s * no[:, 0]], 1) + 0.0
    return P, nP


def ref_line_to_point(X, e):
    m = np.stack([-e[:, 1], e[:, 0]], 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / (m[:, 0] * X[:, 0] + m[:, 1] * X[:, 1])
    return m * inv[:, None] + 0.0


def ref_statuses(P, theta, y_r, corner_base, corner_other):
    # A corner first, then theta = 0 or P = R (coincident contacts; R = (0, y_R) once placed).
    c1, c2 = (np.broadcast_to(np.asarray(False if c is None else c, dtype=bool), (len(P),)) for c in (corner_base, corner_other))  # fmt: skip
    same_point = coincident(np.broadcast_to(np.array([0.0, y_r]), P.shape), P)
    return np.where(c1 | c2, dual.PairStatus.CORNER, np.where((theta == 0.0) | same_point, dual.PairStatus.DEGENERATE, dual.PairStatus.OK)).astype(np.int8)  # fmt: skip


def ref_dual_test(p1, n1, p2, n2, theta, y_r=5.0, strict=False, corner_base=None, corner_other=None, detail=True):  # fmt: skip
    """``dual_test`` as the chain of the paper's array steps it was before it ran one kernel per
    pair: every field of its DualResult, in the order (verdict, status, point, translation, b0,
    base_segment, other_segment, paper_rule_insufficient)."""
    P, nP = dual.place(p1, n1, p2, n2, y_r)
    P, nP = P.reshape(-1, 2), nP.reshape(-1, 2)
    m = len(P)
    status = ref_statuses(P, theta, y_r, corner_base, corner_other)
    t, unresolved, insufficient = dual.solve_translation(P, nP, theta, y_r, strict=strict)
    status[(status == dual.PairStatus.OK) & unresolved] = dual.PairStatus.ORIGIN_UNRESOLVED
    tt = np.where(unresolved, 0.0, t)
    Q = np.stack([P[:, 0], P[:, 1] + tt], 1)
    b0 = 1.0 / (y_r + tt)
    a = b0 * math.tan(theta)
    base = np.stack([np.stack([a, b0], 1), np.stack([-a, b0], 1)], 1)
    other = dual.cone_segment(Q, nP, theta)
    with np.errstate(invalid="ignore"):
        hit, point = seg.segments_intersect(base[:, 0], base[:, 1], other[:, 0], other[:, 1], with_point=detail)  # fmt: skip
    # An end at infinity meets nothing; an unresolved pair has no verdict, t nor P'.
    hit &= np.isfinite(other).all(axis=(1, 2)) & ~unresolved
    other[unresolved] = np.nan
    point = np.full((m, 2), np.nan) if point is None else np.where(hit[:, None], point, np.nan)
    return hit, status, point, np.where(unresolved, np.nan, tt), np.where(unresolved, 1.0 / y_r, b0), base, other, insufficient  # fmt: skip


def ref_cross(a, b):
    return a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]


def ref_in_double_cone(ell, X, n, theta, rtol):
    em, ep = dual.cone_edges(n, theta)
    x, y = X[:, 0], X[:, 1]
    Xh = (x, y, np.ones_like(x))
    u = (-em[:, 1], em[:, 0], x * em[:, 1] - y * em[:, 0])  # the edge lines X~ x (e, 0)
    v = (-ep[:, 1], ep[:, 0], x * ep[:, 1] - y * ep[:, 0])

    def det(a, b, c):
        d = ref_cross(b, c)
        return a[0] * d[0] + a[1] * d[1] + a[2] * d[2]

    def norm(a):
        return np.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])

    da, db = det(ell, v, Xh), det(u, ell, Xh)
    scale = rtol * norm(ell) * norm(Xh)
    da = np.where(np.abs(da) <= scale * norm(v), 0.0, da)
    db = np.where(np.abs(db) <= scale * norm(u), 0.0, db)
    return da * db >= 0.0


def ref_dual_projective(p1, n1, p2, n2, theta, y_r=5.0, corner_base=None, corner_other=None, rtol=seg.RTOL):  # fmt: skip
    """``dual_projective`` as the array steps it was: the fields as :func:`ref_dual_test`'s."""
    P, nP = dual.place(p1, n1, p2, n2, y_r)
    P, nP = P.reshape(-1, 2), nP.reshape(-1, 2)
    m = len(P)
    status = ref_statuses(P, theta, y_r, corner_base, corner_other)
    R, nR = np.tile([0.0, y_r], (m, 1)), np.tile([1.0, 0.0], (m, 1))
    ell = ref_cross((0.0, y_r, 1.0), (P[:, 0], P[:, 1], 1.0))  # the line RP, R~ x P~
    hit = ref_in_double_cone(ell, R, nR, theta, rtol) & ref_in_double_cone(ell, P, nP, theta, rtol)
    with np.errstate(divide="ignore", invalid="ignore"):
        point = np.stack([-ell[0] / ell[2], -ell[1] / ell[2]], -1)
        other = dual.cone_segment(P, nP, theta)
    point[~hit | ~np.isfinite(point).all(axis=1)] = np.nan
    other[~np.isfinite(other)] = np.nan
    return hit, status, point, np.zeros(m), np.full(m, 1.0 / y_r), dual.cone_segment(R, nR, theta), other, np.zeros(m, dtype=bool)  # fmt: skip


DUAL_FIELDS = ("verdict", "status", "point", "translation", "b0", "base_segment", "other_segment", "paper_rule_insufficient")  # fmt: skip


def same_result(r: dual.DualResult, want: tuple[np.ndarray, ...]) -> list[str]:
    """The fields of ``r`` that differ from the reference's by a bit."""
    return [f for f, w in zip(DUAL_FIELDS, want, strict=True) if not (np.asarray(getattr(r, f)).tobytes() == np.asarray(w).tobytes() and same(getattr(r, f), w))]  # fmt: skip


def ref_margins(th, a1, a2):
    b1, b2 = np.pi - a1, np.pi - a2
    return th - np.maximum(a1, b2), th - np.maximum(b1, a2), th - np.maximum(np.minimum(a1, b1), np.minimum(a2, b2))  # fmt: skip


# ----------------------------------------------------------------------------------------
# Inputs
# ----------------------------------------------------------------------------------------


def segment_cases(rng: np.random.Generator, m: int = 20_000) -> list[tuple[np.ndarray, ...]]:
    grid = lambda: rng.integers(-3, 4, size=(m, 2)).astype(float)  # noqa: E731 - ties, collinear
    a1, a2 = rng.normal(size=(m, 2)), rng.normal(size=(m, 2))
    t = rng.random((m, 1))
    near = a1 + t * (a2 - a1) + rng.normal(size=(m, 2)) * 1e-13  # b1 within rounding of a's line
    nan = grid()
    nan[rng.random(m) < 0.05, 0] = np.nan
    inf = grid()
    inf[rng.random(m) < 0.05, 1] = np.inf
    tiny = rng.normal(size=(4, m, 2)) * 1e-160  # squares underflow: hypot's own path
    huge = rng.normal(size=(4, m, 2)) * 1e160  # squares overflow
    return [
        tuple(rng.normal(size=(m, 2)) for _ in range(4)),
        (grid(), grid(), grid(), grid()),
        (a1, a2, near, rng.normal(size=(m, 2))),
        (nan, grid(), grid(), inf),
        tuple(tiny),
        tuple(huge),
    ]


# ----------------------------------------------------------------------------------------
# Tests
# ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("with_point", [True, False])
def test_segments_intersect_is_the_numpy_predicate_bit_for_bit(with_point: bool) -> None:
    for case in segment_cases(np.random.default_rng(1)):
        with np.errstate(all="ignore"):
            h0, p0 = ref_segments_intersect(*case, with_point=with_point)
            h1, p1 = seg.segments_intersect(*case, with_point=with_point)
        assert same(h0, h1)
        assert (p1 is None) if not with_point else same(p0, p1)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(
    ex=st.floats(-1e3, 1e3), ey=st.floats(-1e3, 1e3), tol=st.floats(0, 1e-6),
    sign=st.sampled_from([1.0, -1.0]),
)  # fmt: skip
def test_the_hypot_filter_never_changes_a_comparison(ex: float, ey: float, tol: float, sign: float) -> None:  # fmt: skip
    # Orientations at every ulp from 6 below to 6 above the exact tolerance (sqrt and hypot
    # differ by an ulp or two on many inputs, so some land between them): the filtered
    # tolerance must order each as hypot's does.
    exact = float(np.hypot(ex, ey)) * tol  # libm's, as np.hypot and numba call (not CPython's own)
    o = sign * exact
    for _ in range(6):
        o = math.nextafter(o, -math.inf * sign)
    for _ in range(13):
        z = seg._length_times(ex, ey, tol, o, 2.0 * exact + 1.0)
        assert (abs(o) <= z) == (abs(o) <= exact)
        assert (o > z) == (o > exact) and (o < -z) == (o < -exact)
        o = math.nextafter(o, math.inf * sign)


def test_coincident_and_all_pairs_match_their_numpy_formulas() -> None:
    rng = np.random.default_rng(2)
    p1 = rng.integers(-2, 3, size=(50_000, 2)).astype(float)
    p2 = p1 + rng.choice([0.0, 1e-14, 1e-9, 1.0], size=(50_000, 2))
    for rho in (None, 0.5, rng.uniform(0, 3, 50_000)):
        assert same(coincident(p1, p2, rho), ref_coincident(p1, p2, rho))
    for n, start, stop in ((1, 0, None), (2, 0, None), (7, 3, 20), (100, 17, 9000), (100, 5, 5), (40, 0, 10**9)):  # fmt: skip
        for a, b in zip(contacts.all_pairs(n, start, stop), ref_all_pairs(n, start, stop), strict=True):  # fmt: skip
            assert same(a, b) and a.dtype == b.dtype


def test_place_and_line_to_point_match_their_numpy_formulas() -> None:
    rng = np.random.default_rng(3)
    m = 50_000
    ang = rng.uniform(0, 2 * np.pi, (2, m))
    pb, po = rng.normal(size=(m, 2)), rng.normal(size=(m, 2))
    nb, no = (np.stack([np.cos(a), np.sin(a)], 1) for a in ang)
    for y_r in (5.0, 0.2, -1.0):
        P, nP = dual.place(pb, nb, po, no, y_r)
        P0, nP0 = ref_place(pb, nb, po, no, y_r)
        assert same(P, P0) and same(nP, nP0)
    X = rng.integers(-2, 3, size=(m, 2)).astype(float)  # lines through the origin among them
    assert same(dual.line_to_point(X, nb), ref_line_to_point(X, nb))
    em, ep = dual.cone_edges(nb, 0.4)
    c, s = math.cos(0.4), math.sin(0.4)
    assert same(em, np.stack([c * nb[:, 0] + s * nb[:, 1], c * nb[:, 1] - s * nb[:, 0]], 1))
    assert same(ep, np.stack([c * nb[:, 0] - s * nb[:, 1], c * nb[:, 1] + s * nb[:, 0]], 1))


def test_line_angle_wrap_matches_its_numpy_formula() -> None:
    x = np.concatenate([np.random.default_rng(7).uniform(-20, 20, 50_000), np.pi * np.arange(-6, 7) / 2])  # fmt: skip
    assert same(steps._wrap_half(x), x - math.pi * np.ceil((x - math.pi / 2) / math.pi))
    assert same(steps._wrap_half(x.reshape(3, -1)), steps._wrap_half(x).reshape(3, -1))


def test_nd_inputs_keep_their_pairs_in_place() -> None:
    # (A, B, 2) inputs: each pair's value lands at its own (a, b), whatever the flattening.
    rng = np.random.default_rng(4)
    X, e = rng.normal(size=(3, 5, 2)), rng.normal(size=(3, 5, 2))
    assert same(dual.line_to_point(X, e).reshape(-1, 2), ref_line_to_point(X.reshape(-1, 2), e.reshape(-1, 2)))  # fmt: skip
    inside = dual.origin_in_cone(X, e / np.linalg.norm(e, axis=-1, keepdims=True), 0.5)
    assert inside.shape == (3, 5)
    flat = dual.origin_in_cone(X.reshape(-1, 2), (e / np.linalg.norm(e, axis=-1, keepdims=True)).reshape(-1, 2), 0.5)  # fmt: skip
    assert same(inside.reshape(-1), flat)


def _pairs_of(name: str, n: int = 160) -> tuple[tuple[np.ndarray, ...], np.ndarray, np.ndarray]:
    c = contacts.sample(shapes.builtin(name), n)
    i, j = contacts.all_pairs(n)
    return c.gather(i, j), c.corner[i], c.corner[j]


@pytest.mark.parametrize("name", shapes.builtin_names())
def test_dual_test_is_the_chain_of_the_papers_steps(name: str) -> None:
    # Every field, with and without the points, and its verdicts are dual_verdicts'.
    g, ci, cj = _pairs_of(name)
    # some corners
    ci, cj = ci | (np.arange(len(ci)) % 41 == 0), cj | (np.arange(len(cj)) % 37 == 0)
    for deg in (0.0, 10.0, 45.0, 80.0):
        for strict in (False, True):
            for y_r in (5.0, -0.3):
                args = (*g, math.radians(deg), y_r)
                kw = {"strict": strict, "corner_base": ci, "corner_other": cj}
                r = dual.dual_test(*args, **kw)
                assert not same_result(r, ref_dual_test(*args, **kw)), (deg, strict, y_r)
                v, status, moved = dual.dual_verdicts(*args, **kw)
                assert all(same(a, b) for a, b in zip((v, status, moved), r.coded(), strict=True))
            r = dual.dual_test(*g, math.radians(deg), strict=strict, corner_base=ci, corner_other=cj, detail=False)  # fmt: skip
            assert not same_result(r, ref_dual_test(*g, math.radians(deg), strict=strict, corner_base=ci, corner_other=cj, detail=False))  # fmt: skip


@pytest.mark.parametrize("name", shapes.builtin_names())
def test_dual_projective_is_its_array_steps(name: str) -> None:
    g, ci, cj = _pairs_of(name)
    ci = ci | (np.arange(len(ci)) % 41 == 0)
    for deg in (0.0, 10.0, 45.0, 80.0):
        for y_r in (5.0, -0.3):
            args = (*g, math.radians(deg), y_r)
            r = dual.dual_projective(*args, corner_base=ci, corner_other=cj)
            assert not same_result(r, ref_dual_projective(*args, corner_base=ci, corner_other=cj))
            v, status, moved = dual.dual_projective_verdicts(*args, corner_base=ci, corner_other=cj)
            assert all(same(a, b) for a, b in zip((v, status, moved), r.coded(), strict=True))
    r = dual.dual_projective(*g, math.radians(30.0), rtol=1e-9)
    assert not same_result(r, ref_dual_projective(*g, math.radians(30.0), rtol=1e-9))


def test_dual_tests_on_grids_origins_and_nan() -> None:
    # Integer grids: P on the y-axis, at R and at the origin, lines through the origin, ties;
    # NaN normals at corners (a corner has no normal; NaN elsewhere is refused, test_geometry_
    # checks). Every field of both tests, and their verdicts-only twins.
    rng = np.random.default_rng(5)
    m = 100_000
    for y_r in (5.0, 0.2, -1.0, 1e-9):
        q = rng.integers(-2, 3, size=(4, m, 2)).astype(float)  # P on the y-axis, at R, ...
        a = rng.uniform(0, 2 * np.pi, (2, m))
        q[1], q[3] = (np.stack([np.cos(x), np.sin(x)], 1) for x in a)
        corner = rng.random(m) < 0.01
        q[1][corner] = np.nan
        kw = {"corner_base": corner, "corner_other": None}
        for strict in (False, True):
            r = dual.dual_test(*q, 0.5, y_r, strict=strict, **kw)
            assert not same_result(r, ref_dual_test(*q, 0.5, y_r, strict=strict, **kw))
            assert all(same(a, b) for a, b in zip(dual.dual_verdicts(*q, 0.5, y_r, strict=strict, **kw), r.coded(), strict=True))  # fmt: skip
        assert (r.status == dual.PairStatus.ORIGIN_UNRESOLVED).any() and r.paper_rule_insufficient.any()  # fmt: skip
        assert (r.status == dual.PairStatus.CORNER).any()
        r = dual.dual_projective(*q, 0.5, y_r, **kw)
        assert not same_result(r, ref_dual_projective(*q, 0.5, y_r, **kw))
        assert all(same(a, b) for a, b in zip(dual.dual_projective_verdicts(*q, 0.5, y_r, **kw), r.coded(), strict=True))  # fmt: skip


def test_fused_closed_form_is_nguyen_margins_bit_for_bit() -> None:
    rng = np.random.default_rng(6)
    n = 2000
    p = np.round(rng.normal(size=(n, 2)), 1)  # coincident contacts among them
    a = rng.uniform(0, 2 * np.pi, n)
    nrm = np.stack([np.cos(a), np.sin(a)], 1)
    i, j = rng.integers(0, n, 200_000), rng.integers(0, n, 200_000)
    for th in (0.0, 0.3, 1.2):
        mg = cf.nguyen_margins(p[i], nrm[i], p[j], nrm[j], th, np.full(len(i), 1.3))
        sq, sp, du = ref_margins(th, *cf.chord_angles(p[i], nrm[i], p[j], nrm[j]))
        assert same(np.where(mg.degenerate, np.nan, sq), np.where(mg.degenerate, np.nan, mg.squeeze))  # fmt: skip
        for mode in ("any", "squeeze", "spread"):
            out = np.empty(len(i)), np.empty(len(i)), np.empty(len(i), np.int8), np.empty(len(i), bool)  # fmt: skip
            cv.verdict_margins(cf.contact_columns(p, nrm), i, j, th, 1.3, mode=mode, margin=out[0], dual=out[1], verdict=out[2], degenerate=out[3], scratch=cv.MarginScratch(len(i)))  # fmt: skip
            want = mg.mode_margin(mode)
            assert same(out[0], want) and same(out[1], mg.dual)
            assert same(out[3], mg.degenerate | (th == 0.0))
            verdict = np.where(out[3], -1, (want > 0).astype(np.int8))
            assert same(out[2], verdict.astype(np.int8))


def test_a_kernel_without_a_source_file_compiles_uncached() -> None:
    namespace: dict = {}
    exec("def double(x, out):\n    for k in range(len(x)):\n        out[k] = 2.0 * x[k]\n", namespace)  # fmt: skip
    k = _jit.kernel(namespace["double"])
    out = np.empty(3)
    k(np.arange(3.0), out)
    assert out.tolist() == [0.0, 2.0, 4.0]
    assert k.compiled()._cache.__class__.__name__ == "NullCache"


def test_the_cache_directory_is_named_after_every_kernel_file() -> None:
    # The checkout (an editable install) is writable: the cache lives in its __pycache__.
    d = _jit.cache_dir()
    assert d is not None and Path(d).is_dir()
    assert Path(d).name == "kernels-" + _jit.source_digest(Path(_jit.__file__).parent)


def test_the_y_axis_threshold_of_the_translation() -> None:
    # P = (a, 0) with its cone around the horizontal: the origin is in it. On the y-axis
    # (|P_x| <= 1e-12 max(|P|, |y_R|) = 5e-12 here) Q = P is moved off by y_R / 2, the
    # paper's way; off it the angle rule moves it by a few P_x. Either side of the threshold,
    # including between it and the kernel's cheap bound (2e-12 (|P_x| + |P_y| + |y_R|)).
    theta, y_r = math.radians(30), 5.0
    on = [0.0, 1e-13, 4e-12, 4.99e-12, 5e-12]
    off = [5.01e-12, 6e-12, 9e-12, 1.3e-11, 1e-9]
    P = np.array([[a, 0.0] for a in on + off])
    nP = np.tile([[-1.0, 0.0]], (len(P), 1))
    t, unresolved, _ = dual.solve_translation(P, nP, theta, y_r)
    assert not unresolved.any()
    assert t[: len(on)].tolist() == [0.5 * y_r] * len(on)
    assert np.all(np.abs(t[len(on) :]) < 1e-6) and np.all(t[len(on) :] != 0.0)
