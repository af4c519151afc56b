"""Subcommands of the `motionmodel` CLI: each module defines register(subparsers)."""
