"""Layer 7, verification of dualgrasp itself: cases with expected values, random shapes, faults.

- :mod:`~dualgrasp.verify.campaign`: the campaign (the plan of units, running them, the probe
  under each fault, :func:`~dualgrasp.verify.campaign.run_campaign`); it re-exports the public
  names of the modules below;
- :mod:`~dualgrasp.verify.cases`: the cases as data, and the checks of their expected values;
- :mod:`~dualgrasp.verify.closed_forms`: the hand formulas of the closed-form families;
- :mod:`dualgrasp.geometry.families`: the random shape families (also behind the hypothesis
  strategies of :mod:`dualgrasp.testing.strategies` and the robustness corpora; moved there
  from ``verify.families`` so that the campaign, above the robustness layer, can check it);
- :mod:`~dualgrasp.verify.tally`: the results (checks, runs, fault outcomes, the campaign);
- :mod:`~dualgrasp.verify.fault_catalogue` and :mod:`~dualgrasp.verify.faults`: the injected-fault catalogue, and how its faults are applied;
- ``cases/``: the verification cases, installed with the package.
"""
