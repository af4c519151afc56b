"""Tenants and API keys: the service the admin command and the start-up bootstrap call."""
