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
- ``missing_atan.force_closure``: compares the angle to the normal with mu itself, not
  atan(mu) (``missing-atan``: a widening that grows with mu, not a tolerance);
- ``mu_not_squared.force_closure``: vectorised; the cone as ``f_t^2 < mu f_n^2``
  (``mu-not-squared``);
- ``half_angle_as_full.force_closure``: cones of half-angle atan(mu)/2
  (``half-angle-as-full``);
- ``correct.force_closure``: a correct test, both orientations, strict cones.

Every one of them fails a gate: ``dualgrasp check`` exits 1 and
``dualgrasp.testing.assert_methods_agree`` raises, naming the pattern (only ``correct``
passes; ``--allow squeeze-only`` lets ``squeeze_only`` pass).

n-contact grasps (``f(points (n, d), normals (n, d), mu)``; audit with ``dualgrasp check
--grasps FILE --angle 20 --method examples.flawed.MODULE:force_closure``):

- ``pyramid_k``: 4-edge friction pyramids (diagnosed ``pyramid-k``, k = 4);
- ``torque_blind``: balances forces only (``torque-blind``);
- ``hard_as_soft``: hard contacts given a torsional moment (``hard-as-soft``, ``--contact hard``);
- ``soft_as_hard``: soft contacts without their torsion (``soft-as-hard``, ``--contact soft``);
- ``missing_atan``, ``mu_not_squared``, ``half_angle_as_full``: ``grasp_force_closure``, the
  same friction slips for n contacts (``missing-atan``, ...);
- ``correct.grasp_force_closure``: correct in 2-D (the cone is its two edges).

Benchmark scorers (``dualgrasp score --grasps FILE --method ...``; docs/guide/scores.md):

- ``antipodal.line_test``: the two-contact line test, correct as a line test
  (``antipodal-only`` on soft 3-D jaws; exact in the plane);
- ``antipodal.line_test_abs``: with ``|n . d|`` (``antipodal-only`` + ``sign-blind``);
- ``antipodal.line_test_closed``: with the cone's edge inside (``antipodal-only`` +
  ``closed-cone``);
- ``graspnet_style.PointGraspMetrics3D``: the pattern of graspnetAPI's and Dex-Net's
  ``force_closure`` in their calling convention, loaded as a checkout file
  (``--graspnet examples/flawed/graspnet_style.py``: the three slips at once);
- ``torsion_model.force_closure``: soft fingers with the torsion limit pi r^2 mu, r = 0.2
  (``torsion-model``, ``--finger-radius 0.2``).
"""
