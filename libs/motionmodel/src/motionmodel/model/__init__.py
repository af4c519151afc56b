"""Motion units, DTW, time warps, PCA, the deformable model, knobs, constraint solving."""
