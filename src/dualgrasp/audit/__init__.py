"""Layer 6, audits: many shapes at many angles on a Dask scheduler, resumable record by record.

- :mod:`~dualgrasp.audit.run`: input discovery, tasks, the results store and the scheduler loop.
"""
