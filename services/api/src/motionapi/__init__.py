"""The REST API: FastAPI under /v1, over motionstore (tables, blobs, jobs) and motionmodel.

How the pieces fit and how to add a resource (router + service + task + migration):
``services/api/README.md``.
"""
