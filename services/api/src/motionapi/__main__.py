"""Placeholder entry point until the service lands."""


def main() -> None:
    raise SystemExit("the API is not built yet")
