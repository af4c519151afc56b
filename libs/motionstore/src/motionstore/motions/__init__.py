"""Motion clips: tables (motions, labels, keyframes), the repository, storing a clip, batch import."""
