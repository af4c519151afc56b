"""/v1/commands: scripts ("walk four steps to A", "走四步到达点A") or plans played on a model set."""
