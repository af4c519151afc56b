"""The Celery worker: tasks (by name, from motionstore.tasks) -> pipelines -> motionmodel + motionstore.

Run it with ``celery -A motionworker.app worker``.
"""
