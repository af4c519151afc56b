"""Trained deformable motion models: the table, the repository, the training task contract."""
