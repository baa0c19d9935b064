"""contactst.figures: the paper's figures from a sweep table (needs the plot extra)."""
