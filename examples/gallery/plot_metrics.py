"""
# The GSI against the classical measures

Does the GSI rank grasps like the Ferrari-Canny epsilon and the angular margin? One dot per
pair; Spearman's rank correlation over the force-closure pairs in the titles.
"""

import matplotlib.pyplot as plt

from dualgrasp.compare.analysis import analyse
from dualgrasp.report import figures

a = analyse("ellipse", [30.0], samples=40, methods=["dual", "closed_form"])
plt.figure(figures.metrics_scatter(a, a.angles[0]))
