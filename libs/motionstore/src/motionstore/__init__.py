"""Persistence shared by the API and the worker.

Tables (``models``), repositories (``repositories``), blob storage (``blobs``), the job state
machine (``jobs``) and the task contracts (``tasks``). Nothing here imports the API or the worker:
both import this package, which is how they share tables and task names without importing each
other.
"""
