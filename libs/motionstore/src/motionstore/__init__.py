"""Persistence shared by the API and the worker, one package per resource.

``base`` (declarative base, generic ``Page``, task contract machinery), ``db`` (engine and
sessions), ``errors``, ``config``; then ``tenants``, ``blobs``, ``motions``, ``jobs``,
``motion_models``, ``model_sets``, ``videos``, ``trajectories``: each holds its ``tables``, a
tenant-scoped ``repository`` and, where it has background work, its ``tasks`` contract
(``commands`` is a task contract only: its results are stored motions). ``tables`` gathers every
table on one metadata. Nothing here imports the API or the worker.
"""
