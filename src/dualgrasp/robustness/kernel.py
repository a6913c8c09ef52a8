"""The force-closure test of two contacts as two dots and two crosses (docs/method.md#fc-dots-crosses).

Nguyen's closed form (docs/method.md#oracles) says a pair closes iff the chord d = p2 - p1
lies strictly inside one cone and -d strictly inside the other. With ``q_i = d . n_i`` and
``c_i = |d x n_i|``, "angle(±d, n_i) < theta" is ``tan(angle) = c_i/(±q_i) < tan(theta)``,
i.e. ``±q_i sin(theta) > c_i cos(theta)`` (theta < 90 degrees), so force closure in either
orientation is

    q1 q2 < 0  and  |q1| sin(theta) > c1 cos(theta)  and  |q2| sin(theta) > c2 cos(theta)

(squeezing: q1 > 0 > q2; spreading: q1 < 0 < q2). No arctan, no square root: this is what
makes ``>= 1e7`` perturbed pairs per second possible. The test is the closed form's own
(:func:`dualgrasp.closure.fused.closes_xy`, the kernel of the cross-checker's verdicts):
within :data:`~dualgrasp.config.VERDICT_GUARD` of a tie it takes the sign of the margin
itself, so its verdicts are those of :func:`dualgrasp.closure.closed_form.nguyen_margins` on
every pair, ties included (tests/test_robustness.py checks it).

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

from dualgrasp.closure.fused import closes_xy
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
    lets tabulated contours skip renormalising. This is the inner loop of the Monte Carlo.
    """
    return closes_xy(x1, y1, a1, b1, x2, y2, a2, b2, theta, check_mode(mode))
