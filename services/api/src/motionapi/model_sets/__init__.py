"""/v1/model-sets: one job trains a model per action; commands ask for the set by id or name."""
