"""Parallel-jaw grasps on 3-D meshes: the closing-plane (planar) analysis against 3-D closure.

One module per job (docs/method.md#meshes; hand-derived cases in verification/mesh.md):

- ``load``: mesh files through trimesh and the primitives, validated (watertight, degenerate
  faces, zero volume, units as given);
- ``jaw``: grasps (axis point, direction, closing-plane normal) and the jaws' contacts by
  ray casting; ``sampling``: seeded antipodal (Dex-Net style) and uniform samplers;
  ``grasp_file``: users' grasps as JSON;
- ``section``: the closing plane's section as a dualgrasp polygon with the contacts on it;
- ``oracles3d``: the 3-D soft-contact oracles of :mod:`dualgrasp.grasps`;
- ``analysis``: the three analyses per grasp; ``causes``: one cause per disagreement;
- ``objects``, ``audit``: object sets and their Dask audit; ``bench``: throughput.
"""
