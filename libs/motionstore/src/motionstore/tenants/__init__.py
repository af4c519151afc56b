"""Tenants: the table of tenants and API keys, key generation and digests, the repository."""
