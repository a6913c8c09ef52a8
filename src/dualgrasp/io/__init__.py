"""Layer 0, input: shapes and contact pairs read from files, every bad input refused in one line.

- :mod:`~dualgrasp.io.files`: shape JSON / CSV, contact-pair CSV, and :func:`load_shape`, which
  dispatches on the file type (built-in names too);
- :mod:`~dualgrasp.io.svg`: shapes from SVG drawings;
- :mod:`~dualgrasp.io.mask`: shapes from segmentation masks (PNG, NPY).
"""
