"""Framework-free service functions: keyword-only, given a session, a blob store and a queue.

Routers call exactly one of these per request; tests call them without HTTP.
"""
