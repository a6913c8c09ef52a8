"""
# The dual space

The paper's construction at 60 degrees: R' and the segments of homologous points (Fig. 3),
and the standardised segments at the OGP with L0, Lp1 and Lp2 (Figs. 5-6).
"""

import matplotlib.pyplot as plt

from dualgrasp.compare.analysis import analyse
from dualgrasp.report import figures

a = analyse("paper-quadrangle", [60.0], samples=30, methods=["dual"])
plt.figure(figures.dual_space(a, a.angles[0]))
