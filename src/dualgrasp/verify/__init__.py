"""Layer 7, verification of dualgrasp itself: cases with expected values, random shapes, faults.

- :mod:`~dualgrasp.verify.campaign`: the campaign (cases, random families, hand counts);
- :mod:`~dualgrasp.verify.faults`: the injected-fault catalogue;
- ``cases/``: the verification cases, installed with the package.
"""
