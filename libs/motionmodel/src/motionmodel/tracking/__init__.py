"""Video, detection, multi-object tracking, ground plane, path units."""
