"""
# Auditing your own method

A force-closure function of your own (here a flawed one that tests lines, not forces) runs
beside the built-in methods; its verdict map against the closed form and example
disagreements drawn on the shape, with the diagnosis.
"""

import matplotlib.pyplot as plt

from dualgrasp.compare.analysis import analyse
from dualgrasp.report import figures


def sign_blind(p1, n1, p2, n2, mu):
    """Force closure if the chord lies in both double cones (blind to the push direction)."""
    import numpy as np

    d = p2 - p1
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    cos = np.cos(np.arctan(mu))
    return (np.abs(np.sum(n1 * d, axis=1)) >= cos) & (np.abs(np.sum(n2 * d, axis=1)) >= cos)


a = analyse("comb", [30.0], samples=40, methods={"mine": sign_blind, "closed_form": None, "dual": None})
plt.figure(figures.audited_method(a, a.angles[0], "mine"))
