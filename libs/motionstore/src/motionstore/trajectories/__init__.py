"""Pedestrian paths uploaded directly: the table and the repository."""
