"""Sweeps: families of fractals, one spec's parameters varied, measured against theory
(:mod:`~lsyspipe.sweep.model`: the file; :mod:`~lsyspipe.sweep.run`: the work, here or on
a Dask cluster, :mod:`~lsyspipe.sweep.cluster`; :mod:`~lsyspipe.sweep.report`: its page)."""
