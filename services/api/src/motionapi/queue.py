"""Sending tasks by name over Celery (the API never imports the worker)."""

from __future__ import annotations

from celery import Celery

from motionstore.base import JobMessage, TaskSpec, celery_config


class CeleryQueue:
    """A :class:`motionstore.base.TaskQueue` backed by a Celery producer."""

    def __init__(self, broker_url: str) -> None:
        self.app = Celery("motionapi", set_as_current=False)
        self.app.conf.update(celery_config(broker_url))

    def send(self, spec: TaskSpec, message: JobMessage) -> None:
        self.app.send_task(spec.name, kwargs=message.model_dump(mode="json"), queue=spec.queue)

    def ping(self) -> None:
        with self.app.connection_for_write() as connection:
            connection.ensure_connection(max_retries=1, timeout=2)
