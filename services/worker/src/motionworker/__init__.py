"""The Celery worker: tasks (by name, from motionstore.base.REGISTRY) -> pipelines -> motionmodel + motionstore.

Run it with ``celery -A motionworker.app worker``; adding a job kind is step 5 of
``services/api/README.md``.
"""
