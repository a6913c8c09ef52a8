"""Layer 2, the paper's method: the dual-space test and the Grasp Stability Index.

- :mod:`~dualgrasp.dual.construction`: place, translate, map the cones to dual segments and
  intersect them (Fact 1), literally and in its projective form, vectorised over pairs;
- :mod:`~dualgrasp.dual.gsi`: standardisation (Proposition 1), the GSI (eqs. (5)-(7)), GSI
  curves along the contour and GSI maps over all pairs;
- :mod:`~dualgrasp.dual.paper`: the numbers the paper publishes, for the demo and the report.

The method is described in ``docs/method.md``.
"""
