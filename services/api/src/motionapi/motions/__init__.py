"""The motions resource: schemas, a framework-free service, one router."""
