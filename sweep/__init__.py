"""contactst.sweep: fan the solver out over a grid of s = sigma/(mu R) (issue 3; not built yet)."""
