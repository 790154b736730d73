"""Payload-layer controllers behind one interface (``slung_env.control.base.Controller``).

Build them by name with ``slung_env.control.registry.make_controller``: ``dea-nominal``
(DEA, no QP), ``dea`` (DEA + QP), ``at-dea`` (DEA + QP + adaptive tuning), ``pd`` (cascaded
PD baseline) and ``hover-pd`` (the simulation core's demo law). Submodules are imported on
demand because the DEA's numba kernels take ~0.4 s to load.
"""
