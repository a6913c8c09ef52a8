"""Layer 4b, diagnosis of an external method: which known bug pattern its disagreements fit.

- :mod:`~dualgrasp.diagnosis.probes`: the probe battery, pairs placed at known angular depths;
- :mod:`~dualgrasp.diagnosis.diagnose`: fitting the bug patterns to a method's verdicts
  (:class:`~dualgrasp.diagnosis.diagnose.Diagnosis`, :func:`~dualgrasp.diagnosis.diagnose.diagnose`),
  in steps:
- :mod:`~dualgrasp.diagnosis.geometry`: the per-pair angles and margins the patterns are
  predicted from (:class:`~dualgrasp.diagnosis.geometry.PairAngles`), and the signed ε;
- :mod:`~dualgrasp.diagnosis.patterns`: each pattern's predicted verdicts, their fit, and the
  choice of the pattern that is named;
- :mod:`~dualgrasp.diagnosis.evidence`: counts per source, example pairs, the ε audit;
- :mod:`~dualgrasp.diagnosis.describe`: a diagnosis in plain words.
"""
