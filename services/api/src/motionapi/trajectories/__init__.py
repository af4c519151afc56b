"""The trajectories resource: schemas, a framework-free service, one router."""
