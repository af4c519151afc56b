"""Persistence shared by the API and the worker."""
