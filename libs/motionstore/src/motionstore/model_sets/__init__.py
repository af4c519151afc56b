"""Model sets: one model per action on one skeleton, trained together by one job and named, so a
command can ask for "walk" and "run" by the set's id or name."""
