"""The Grasp Stability Index (section 4: Propositions 1-2, eqs. (5)-(7)) and its curves.

The pipeline, each step testable alone:

1. :func:`standardise` (Proposition 1, closed form): every line of P's friction cone is
   moved parallel to itself through R, so a line at angle phi to R's normal lands on the
   extension of R' (the line ``b = b0``) at ``u = -b0 tan(phi)``;
   :func:`standardise_traced` does the same the way Fig. 5(b) draws it (trace lines through
   the dual images of two points A, B on P's tangent line), as a check of the closed form;
2. :func:`gsi_pairs` scores pairs with eqs. (5)-(7), vectorised; graspability is Fact 1,
   decided by the same predicate as :mod:`dualgrasp.dual.construction` (:func:`closure.sign_blind_margin`,
   which the literal and projective dual tests equal);
3. :func:`gsi_curve` fixes the base point R and follows the contour CCW: sections, jumps at
   corners and the Optimal Grasp Point (OGP) refined on the continuous contour;
4. :func:`gsi_map` scores all ordered pairs of N sampled contacts.

Angles of the pair-level functions are radians (``theta``, as in :mod:`dualgrasp.dual.construction`);
the shape-level functions take the half-angle in degrees (``half_angle_deg``) or ``mu``.

Examples
--------
Fig. 2's C, straight across a parallel side: the GSI is tan(theta).

>>> import numpy as np
>>> r = gsi_pairs([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]], np.radians(20))
>>> round(float(r.gsi[0]), 4), bool(r.graspable[0]), bool(r.wrapped[0])
(0.364, True, False)
>>> from dualgrasp.geometry.shapes import builtin
>>> c = gsi_curve(builtin("paper-quadrangle"), 30.0)
>>> round(c.optimal_s, 2), round(c.optimal_gsi, 4)
(7.62, 0.1354)
"""

from __future__ import annotations

# The implementation, by step: pairs.py (the half-angle, the standardisation, eqs. (5)-(7)),
# curve.py (curves around the contour, the OGP), map.py (all-pairs maps).
from .curve import (
    CURVE_BYTES_PER_SAMPLE,
    DEFAULT_CURVE_SAMPLES,
    SNAP,
    Discontinuity,
    GsiCurve,
    check_curve_samples,
    default_base,
    gsi_curve,
)
from .map import DEFAULT_MAP_SAMPLES, MAP_MAX_SAMPLES, GsiMap, check_map_samples, gsi_map
from .pairs import (
    ANGLE_TOL,
    GsiPairs,
    Standardised,
    TracedStandardisation,
    gsi_pairs,
    half_angle_from,
    standard_u,
    standardise,
    standardise_traced,
)

__all__ = [
    "Standardised",
    "TracedStandardisation",
    "GsiPairs",
    "Discontinuity",
    "GsiCurve",
    "GsiMap",
    "standard_u",
    "standardise",
    "standardise_traced",
    "gsi_pairs",
    "gsi_curve",
    "gsi_map",
    "half_angle_from",
    "default_base",
    "check_curve_samples",
    "check_map_samples",
    "DEFAULT_CURVE_SAMPLES",
    "DEFAULT_MAP_SAMPLES",
    "CURVE_BYTES_PER_SAMPLE",
    "MAP_MAX_SAMPLES",
    "ANGLE_TOL",
    "SNAP",
]
