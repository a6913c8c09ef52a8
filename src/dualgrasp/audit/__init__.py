"""Layer 6, audits: many shapes at many angles on a Dask scheduler, resumable record by record.

- :mod:`~dualgrasp.audit.inputs`: input discovery, content hashes, loading a file from its hashed bytes.
- :mod:`~dualgrasp.audit.tasks`: tasks and their keys, the worker function and its records.
- :mod:`~dualgrasp.audit.store`: the results directory (records, manifest) and their totals.
- :mod:`~dualgrasp.audit.run`: the scheduler loop, and every public name of the above.
"""
