"""The jobs resource: schemas, a framework-free service, one router."""
