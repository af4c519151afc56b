"""The deformable motion model (METHOD.md sections 3 to 6): units, alignment, PCA, knobs, constraints.

Modules, in the order the method uses them:

- ``units``: clips cut into unit instances at keyframes (walk/run: left foot landing to left
  foot landing), grouped by keyframe-label sequence; ``labelling``: keyframes propagated from
  labelled exemplars by the Lee et al. frame distance.
- ``encoding``: the invertible per-frame pose vector of K characters, with joint weights.
- ``dtw``, ``warps``, ``alignment``: segment-wise DTW between keyframes, strictly increasing
  warps, shapes on the reference axis.
- ``pca``, ``deformable``: geometry PCA on the shapes, timing PCA on ``ln(W(t) - W(t-1))``,
  ``M(alpha, beta)``, the Gaussian prior.
- ``synthesis``, ``footplant``: playing pieces (a cycle or one of its steps) chained end to
  start, planted feet pinned by two-bone IK.
- ``knobs``: measured attributes -> (alpha, beta); ``constraints``: MAP synthesis under end
  pose, duration, foot-plant and hand constraints; ``generate``: one call from a request.
- ``training``, ``evaluation``, ``report``, ``reconstruct``: the pipeline, projection,
  plausibility and reconstruction error; ``storage``: the versioned ``.npz`` model file.

Entry points: ``training.train_model(clips, action="walk")``, ``generate.generate(model, ...)``,
``storage.save_model`` / ``load_model``.
"""
