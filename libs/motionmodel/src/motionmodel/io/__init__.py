"""Readers and writers: BVH, ASF/AMC, glTF/GLB, trajectories."""
