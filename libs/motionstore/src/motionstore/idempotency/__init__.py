"""Idempotency keys of creating requests: the table and the repository that records and replays them."""
