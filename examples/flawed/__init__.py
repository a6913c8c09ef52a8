"""Small, deliberately flawed two-finger force-closure tests, for auditing with dualgrasp.

Each module is written the way such code is often written in practice, with one bug that
``dualgrasp check SHAPE --angle 30 --method examples.flawed.MODULE:NAME`` finds and names.
They do not import dualgrasp: they stand for anyone's code. Contacts are positions and
**inward** unit normals as numpy arrays; ``mu`` is the friction coefficient.

- ``sign_blind.force_closure``: tests the pair's *line* against both friction cones, so it
  cannot tell pushing from pulling (accepts mixed pairs on non-convex shapes);
- ``squeeze_only.force_closure``: vectorised; only tests fingers squeezing towards each
  other (misses spread grasps inside notches);
- ``closed_cone.force_closure``: includes the cone boundary (``<=`` where ``<`` is needed);
- ``epsilon_tolerance.epsilon``: vectorised Ferrari-Canny ε (a metric: declare
  ``,metric``) that treats "within 1e-3 of containing the origin" as containing it;
- ``correct.force_closure``: a correct test, both orientations, strict cones.

n-contact grasps (``f(points (n, d), normals (n, d), mu)``; audit with ``dualgrasp check
--grasps FILE --angle 20 --method examples.flawed.MODULE:force_closure``):

- ``pyramid_k``: 4-edge friction pyramids (diagnosed ``pyramid-k``, k = 4);
- ``torque_blind``: balances forces only (``torque-blind``);
- ``hard_as_soft``: hard contacts given a torsional moment (``hard-as-soft``, ``--contact hard``);
- ``soft_as_hard``: soft contacts without their torsion (``soft-as-hard``, ``--contact soft``).
"""
