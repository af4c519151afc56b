"""The videos resource: schemas, a framework-free service, one router."""
