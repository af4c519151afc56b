"""Commands: the task contract of a command played in the background (its result is stored motions)."""
