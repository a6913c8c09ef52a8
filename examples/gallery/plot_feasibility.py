"""
# Feasibility and difference maps

The reference oracle's force-closure map over (s1, s2), both CCW from R, and for each other
method a difference map: who said yes, who said no, and the cause.
"""

import matplotlib.pyplot as plt

from dualgrasp.compare.analysis import analyse
from dualgrasp.report import figures

a = analyse("comb", [30.0], samples=50, methods=["dual", "dual_projective", "closed_form", "lp"])
plt.figure(figures.feasibility(a, a.angles[0]))
