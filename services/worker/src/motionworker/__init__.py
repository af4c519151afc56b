"""The Celery worker: each registered task name -> its pipeline -> motionmodel and motionstore.

Run it with ``celery -A motionworker.app worker``; adding a job kind is step 5 of
``services/api/README.md``.
"""
