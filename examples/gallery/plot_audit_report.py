"""
# An audit's figures

Several shapes at several angles (what `dualgrasp audit` runs on Dask, here in-process): where
the methods disagree by shape and angle, why (pairs by cause), and the worst tasks' maps.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from dualgrasp.audit.run import ResultsStore, discover_inputs, make_tasks, run_task
from dualgrasp.report import audit_figures
from dualgrasp.report.audit import audit_summary

store = ResultsStore(Path(tempfile.mkdtemp()) / "results")
for t in make_tasks(discover_inputs(["square", "L-shape", "comb"]), [30.0, 60.0], samples=30, methods="dual,closed_form"):
    store.write(run_task(t.to_dict()))
s = audit_summary(store.root)
plt.figure(audit_figures.agreement_by_shape(s))
plt.figure(audit_figures.causes_by_angle(s))
plt.figure(audit_figures.worst_maps(s))
