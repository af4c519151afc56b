"""Crowd videos: the table, the repository, the tracking task contract."""
