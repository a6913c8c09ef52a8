"""
# GSI curves and graspable sections

The paper's Fig. 8: the Grasp Stability Index of every contour point paired with the base
point R, against the CCW distance from R, at half-angles 30 and 60 degrees; then where along
the contour a second finger can go.
"""

import matplotlib.pyplot as plt

from dualgrasp.compare.analysis import analyse
from dualgrasp.dual.paper import PAPER
from dualgrasp.report import figures

a = analyse("paper-quadrangle", [30.0, 60.0], samples=40, methods=["dual", "closed_form"])
plt.figure(figures.gsi_curves(a, PAPER))
plt.figure(figures.sections(a))
