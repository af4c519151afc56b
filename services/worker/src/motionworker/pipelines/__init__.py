"""One module per job kind: ``run(context) -> result dict``; they never touch job state."""
