"""Liveness, readiness and metrics: a service and one router."""
