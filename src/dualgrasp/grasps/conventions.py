"""Other codes' wrench layouts, and the distance of the origin to their hull (docs/method.md#closed-hull).

A force-closure test that works on the convex hull of primitive wrenches (Dex-Net's
``force_closure_qp`` and ``ferrari_canny_L1``) sees a hull whose shape depends on choices of
its own:

- the tangent frame its k cone edges are laid out in (``frame``): dualgrasp's
  (`dualgrasp.grasps.matrix.tangent_frames`) or ``x-aligned``, t1 the tangent plane's
  direction closest to the object's x axis among 1000 sampled angles, as Dex-Net's
  ``Contact3D.tangents`` picks it;
- the edges' length: unit, or ``n + mu t`` as generated (Dex-Net);
- the torque scale: torques divided by rho, or multiplied by a constant (Dex-Net's
  ``torque_scaling``, 0.01 in its configuration), about the contacts' centroid;
- soft contacts' torsion: none, bounded (each edge with ±gamma f_n, dualgrasp's model), or
  *free*: two columns ±(0, c n) per contact with no normal force behind them
  (``pi r^2 mu`` times the torque scale in Dex-Net's grasp matrix).

:class:`WrenchLayout` states those choices; :func:`layout_wrenches` builds the columns and
:func:`min_norm_distance` the Euclidean distance of the origin to their convex hull (0
inside), a second-order cone program per grasp solved by Clarabel.

Examples
--------
>>> from dualgrasp.grasps.model import GraspBatch
>>> b = GraspBatch.from_lists([[[-1, 0, 0], [1, 0, 0]]], [[[1, 0, 0], [-1, 0, 0]]], mu=0.5)
>>> W = layout_wrenches(b, np.array([0]), WrenchLayout(edges=4))
>>> W.shape
(1, 8, 6)
>>> float(min_norm_distance(W)[0]) < 1e-7   # the origin is in the (flat) hull
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from dualgrasp.closure.clarabel_backend import solve_program
from dualgrasp.closure.programs import SOLVED, PairProgram
from dualgrasp.config import DEXNET_FINGER_RADIUS, GRASP_SOLVER_BATCH
from dualgrasp.errors import InputError

from .matrix import tangent_frames
from .model import GraspBatch

__all__ = ["FRAMES", "TORSIONS", "WrenchLayout", "DEXNET_LAYOUT", "layout_wrenches", "min_norm_distance"]  # fmt: skip

FloatArray = NDArray[np.float64]

FRAMES = ("dualgrasp", "x-aligned")
TORSIONS = ("none", "bounded", "free")


@dataclass(frozen=True)
class WrenchLayout:
    """How a code lays out its primitive wrenches (see the module docstring).

    Attributes
    ----------
    edges : int
        k, the cone's edges (3-D; in the plane a cone is its two edges).
    frame : {"dualgrasp", "x-aligned"}
    unit_edges : bool
        Unit edge forces (dualgrasp), or ``n + mu t`` (Dex-Net).
    torque_scale : float or None
        Torques times this (Dex-Net's torque_scaling); None divides them by rho (dualgrasp).
    torsion : {"none", "bounded", "free"}
        Soft contacts' torsion (see the module docstring); hard contacts have none.
    finger_radius : float
        r of the free torsion's pi r^2 mu.
    """

    edges: int = 8
    frame: str = "dualgrasp"
    unit_edges: bool = True
    torque_scale: float | None = None
    torsion: str = "none"
    finger_radius: float = DEXNET_FINGER_RADIUS

    def __post_init__(self) -> None:
        if self.frame not in FRAMES or self.torsion not in TORSIONS or self.edges < 3:
            raise InputError(f"bad wrench layout {self}")

    def describe(self) -> str:
        scale = "torques / rho" if self.torque_scale is None else f"torques x {self.torque_scale:g}"
        edges = "unit edges" if self.unit_edges else "edges n + mu t"
        return f"{self.edges} edges in the {self.frame} frame, {edges}, {scale}, torsion {self.torsion}"  # fmt: skip


#: Dex-Net's layout as its test configuration states it (8 cone faces, torque_scaling 0.01).
DEXNET_LAYOUT = WrenchLayout(edges=8, frame="x-aligned", unit_edges=False, torque_scale=0.01)


#: Angles Dex-Net's ``Contact3D.tangents`` samples to align t1 with the object's x axis.
X_ALIGN_SAMPLES = 1000


def _x_aligned(normals: FloatArray) -> FloatArray:
    """Tangent frames (..., 2, 3) as Dex-Net lays them out: a right-handed basis (x, y) of
    the tangent plane from the SVD of the normal, then t1 the first of 1000 sampled
    directions cos(a) x + sin(a) y with the largest (positive) dot with e_x, t2 = n x t1."""
    flat = normals.reshape(-1, 3)
    out = np.empty((flat.shape[0], 2, 3))
    a = 2.0 * np.pi * np.arange(X_ALIGN_SAMPLES) / X_ALIGN_SAMPLES
    for i, n in enumerate(flat):
        U, _, _ = np.linalg.svd(n.reshape(3, 1))
        x, y = U[:, 1], U[:, 2]
        if np.cross(x, y) @ n < 0:
            y = -y
        dots = np.cos(a) * x[0] + np.sin(a) * y[0]
        best = int(np.argmax(dots)) if dots.max() > 0 else 0
        t1 = np.cos(a[best]) * x + np.sin(a[best]) * y
        out[i] = (t1, np.cross(n, t1))
    return out.reshape(*normals.shape[:-1], 2, 3)


def layout_wrenches(batch: GraspBatch, index: NDArray[np.intp], layout: WrenchLayout) -> FloatArray:  # fmt: skip
    """The primitive wrenches (M, w, D) of grasps ``index`` (n contacts each) in ``layout``."""
    P, N = batch.stacked(index)
    M, n, d = P.shape
    mu = batch.mu[index]
    centre = batch.center[index][:, None, None, :]
    if d == 2:
        T = tangent_frames(N)[:, :, 0, :]
        E = N[:, :, None, :] + mu[:, None, None, None] * np.stack([T, -T], axis=2)
    else:
        T = tangent_frames(N) if layout.frame == "dualgrasp" else _x_aligned(N)
        phi = 2.0 * np.pi * np.arange(layout.edges) / layout.edges
        tang = np.cos(phi)[None, None, :, None] * T[:, :, None, 0, :] + np.sin(phi)[None, None, :, None] * T[:, :, None, 1, :]  # fmt: skip
        E = N[:, :, None, :] + mu[:, None, None, None] * tang
    fn = np.ones(E.shape[:3])
    if layout.unit_edges:
        length = np.linalg.norm(E, axis=-1)
        E, fn = E / length[..., None], 1.0 / length
    arm = P[:, :, None, :] - centre
    if layout.torque_scale is None:
        arm = arm / batch.rho[index][:, None, None, None]
        scale = 1.0 / batch.rho[index]
    else:
        arm = arm * layout.torque_scale
        scale = np.full(M, layout.torque_scale)
    arm, E2 = np.broadcast_arrays(arm, E)
    torque = (arm[..., 0] * E2[..., 1] - arm[..., 1] * E2[..., 0])[..., None] if d == 2 else np.cross(arm, E2)  # fmt: skip
    W = np.concatenate([E2, torque], axis=-1)  # (M, n, e, D)
    soft = batch.contact == "soft" and d == 3
    twist = np.concatenate([np.zeros_like(N), N], axis=-1)[:, :, None, :]  # (M, n, 1, D)
    if soft and layout.torsion == "bounded":
        g = (batch.gamma[index] * scale)[:, None, None, None]
        W = np.concatenate([W + g * fn[..., None] * twist, W - g * fn[..., None] * twist], axis=2)
    W = W.reshape(M, -1, W.shape[-1])
    if soft and layout.torsion == "free":
        c = (math.pi * layout.finger_radius**2 * mu * scale)[:, None, None, None]
        free = np.concatenate([c * twist, -c * twist], axis=2).reshape(M, -1, W.shape[-1])
        W = np.concatenate([W, free], axis=1)
    return W


def _program(W: FloatArray) -> PairProgram:
    """min t s.t. ||W^T lam|| <= t, lam >= 0, 1^T lam = 1, for each grasp (M, w, D)."""
    M, w, D = W.shape
    nv = w + 1
    m = 1 + w + 1 + D
    A = np.zeros((M, m, nv))
    mask = np.zeros((m, nv), dtype=bool)
    b = np.zeros(m)
    A[:, 0, :w] = 1.0  # 1^T lam = 1
    mask[0, :w] = True
    b[0] = 1.0
    for i in range(w):  # lam_i >= 0
        A[:, 1 + i, i] = -1.0
        mask[1 + i, i] = True
    A[:, 1 + w, w] = -1.0  # (t, W^T lam) in Q^(D + 1)
    mask[1 + w, w] = True
    A[:, 2 + w :, :w] = -W.transpose(0, 2, 1)
    mask[2 + w :, :w] = True
    q = np.zeros(nv)
    q[w] = 1.0
    cols, rows = np.nonzero(mask.T)
    return PairProgram(
        kind="min_norm", mode="any", A=A, b=b, q=q,
        cones=(("zero", 1), ("nonneg", w), ("soc", D + 1)),
        rows=rows.astype(np.intp), cols=cols.astype(np.intp), t_index=w,
    )  # fmt: skip


def min_norm_distance(W: FloatArray) -> FloatArray:
    """Distance (M,) of the origin to the convex hull of each grasp's wrenches (M, w, D);
    NaN where the solver did not report Solved.

    Examples
    --------
    >>> W = np.array([[[1.0, 1.0], [1.0, -1.0]]])   # the segment x = 1
    >>> round(float(min_norm_distance(W)[0]), 6)
    1.0
    """
    if W.shape[0] == 0:
        return np.zeros(0)
    t, status = solve_program(_program(W), batch_size=GRASP_SOLVER_BATCH)
    return np.where(status == SOLVED, np.maximum(t, 0.0), np.nan)
