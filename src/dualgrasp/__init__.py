"""dualgrasp: planar two-finger grasp analysis in the dual space.

The paper's dual-space test and Grasp Stability Index, checked against independent
force-closure programs (closed forms, LP and SOCP solved with Clarabel).
"""

from __future__ import annotations

__version__ = "0.1.0"
