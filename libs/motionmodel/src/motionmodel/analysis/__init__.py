"""Contacts and keyframes, pose features and frame distance, measurements."""
