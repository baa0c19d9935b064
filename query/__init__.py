"""contactst._query: d and a for any (W, sigma, mu, R) from a sweep table."""
