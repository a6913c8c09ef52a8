"""Layer 1, geometry: closed planar contours and the contacts sampled on them.

- :mod:`~dualgrasp.geometry.shapes`: polygons, ellipses, superellipses, periodic splines
  (arc-length parametrisation, normals, curvature, corners, area, centroid) and the built-ins;
- :mod:`~dualgrasp.geometry.contacts`: contacts sampled by arc length (never on a corner) and the
  enumeration of ordered pairs;
- :mod:`~dualgrasp.geometry.segments`: the one segment-intersection predicate.
"""
