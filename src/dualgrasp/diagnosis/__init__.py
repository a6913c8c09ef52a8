"""Layer 4b, diagnosis of an external method: which known bug pattern its disagreements fit.

- :mod:`~dualgrasp.diagnosis.probes`: the probe battery, pairs placed at known angular depths;
- :mod:`~dualgrasp.diagnosis.diagnose`: fitting the bug patterns to a method's verdicts.
"""
