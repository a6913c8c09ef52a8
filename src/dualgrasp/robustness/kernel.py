"""The force-closure test of two contacts as two dots and two crosses (docs/method.md#fc-dots-crosses).

Nguyen's closed form (docs/method.md#oracles) says a pair closes iff the chord d = p2 - p1
lies strictly inside one cone and -d strictly inside the other. With ``q_i = d . n_i`` and
``c_i = |d x n_i|``, "angle(±d, n_i) < theta" is ``tan(angle) = c_i/(±q_i) < tan(theta)``,
i.e. ``±q_i sin(theta) > c_i cos(theta)`` (theta < 90 degrees), so force closure in either
orientation is

    q1 q2 < 0  and  |q1| sin(theta) > c1 cos(theta)  and  |q2| sin(theta) > c2 cos(theta)

(squeezing: q1 > 0 > q2; spreading: q1 < 0 < q2). No arctan, no square root: this is what
makes ``>= 1e7`` perturbed pairs per second possible. Its verdicts equal the sign of
:func:`dualgrasp.closure.closed_form.nguyen_margins` (tests/test_robustness.py checks it).

Examples
--------
>>> import numpy as np
>>> fc_verdict(np.array([[0.0, 0]]), np.array([[1.0, 0]]), np.array([[1.0, 0.1]]),
...            np.array([[-1.0, 0]]), 0.3).tolist()
[True]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.config import check_mode

__all__ = ["fc_verdict", "fc_verdict_xy"]


def fc_verdict(
    p1: NDArray[np.float64],
    n1: NDArray[np.float64],
    p2: NDArray[np.float64],
    n2: NDArray[np.float64],
    theta: ArrayLike,
    mode: str = "any",
) -> NDArray[np.bool_]:
    """True where the pair is in force closure (docs/method.md#fc-dots-crosses), vectorised.

    Parameters
    ----------
    p1, n1, p2, n2 : ndarray (..., 2)
        Positions and inward unit normals.
    theta : float or ndarray (...)
        Friction half-angle(s) in radians (an array for an uncertain mu).
    mode : {"any", "squeeze", "spread"}

    Examples
    --------
    >>> import numpy as np
    >>> p1, n1 = np.array([[0.0, 0]]), np.array([[-1.0, 0]])
    >>> p2, n2 = np.array([[1.0, 0]]), np.array([[1.0, 0]])  # a notch: spreading closes
    >>> fc_verdict(p1, n1, p2, n2, 0.3).tolist(), fc_verdict(p1, n1, p2, n2, 0.3, "squeeze").tolist()
    ([True], [False])
    """
    return fc_verdict_xy(
        p1[..., 0], p1[..., 1], n1[..., 0], n1[..., 1],
        p2[..., 0], p2[..., 1], n2[..., 0], n2[..., 1], theta, mode,
    )  # fmt: skip


def fc_verdict_xy(
    x1: NDArray[np.float64],
    y1: NDArray[np.float64],
    a1: NDArray[np.float64],
    b1: NDArray[np.float64],  # fmt: skip
    x2: NDArray[np.float64],
    y2: NDArray[np.float64],
    a2: NDArray[np.float64],
    b2: NDArray[np.float64],  # fmt: skip
    theta: ArrayLike,
    mode: str = "any",
) -> NDArray[np.bool_]:
    """:func:`fc_verdict` on coordinates: positions (x, y) and normals (a, b) of both contacts.

    The normals need not be unit vectors (the test is homogeneous in each normal), which
    lets tabulated contours skip renormalising. Temporaries are reused in place: this is
    the inner loop of the Monte Carlo.
    """
    mode = check_mode(mode)
    th = np.asarray(theta, dtype=float)
    cos, sin = np.cos(th), np.sin(th)
    dx = x2 - x1
    dy = y2 - y1
    q1 = dx * a1
    q1 += dy * b1
    q2 = dx * a2
    q2 += dy * b2
    c1 = dx * b1
    c1 -= dy * a1
    c2 = dx * b2
    c2 -= dy * a2
    if mode == "squeeze":
        ok = (q1 > 0) & (q2 < 0)
    elif mode == "spread":
        ok = (q1 < 0) & (q2 > 0)
    else:
        ok = (q1 * q2) < 0
    # docs/method.md#fc-dots-crosses: |q_i| sin(theta) > |d x n_i| cos(theta), both contacts
    for q, c in ((q1, c1), (q2, c2)):
        np.abs(q, out=q)
        q *= sin
        np.abs(c, out=c)
        c *= cos
        ok &= q > c
    return ok
