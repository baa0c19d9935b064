"""contactst.cli: the command-line interface (typer)."""
