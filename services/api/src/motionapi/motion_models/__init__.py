"""The motion_models resource: schemas, a framework-free service, one router."""
