"""
# Work space with disagreeing pairs

The L-shape at 45 degrees: R, the OGP and its grasp line, a few friction cones, and example
pairs on which the dual test and the force-closure programs disagree, coloured by cause.
"""

import matplotlib.pyplot as plt

from dualgrasp.compare.analysis import analyse
from dualgrasp.report import figures

a = analyse("L-shape", [45.0], samples=40, methods=["dual", "closed_form"])
plt.figure(figures.workspace(a, a.angles[0]))
