"""Layer 4, comparison: every method on the same pairs, and one cause for every disagreement.

- :mod:`~dualgrasp.compare.crosscheck`: runs the registered methods (:mod:`dualgrasp.methods`) on
  a batch of pairs and keeps their verdicts (:class:`CrossCheck`);
- :mod:`~dualgrasp.compare.analysis`: a shape at several angles (GSI curve, cross-check, rank
  correlations) for the report.
"""
