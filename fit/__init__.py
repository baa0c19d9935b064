"""contactst._fit: work of adhesion W and surface tension sigma from measured
beads (radius R, depth d and/or contact radius a), by least squares on the
FE surface of contactst._query, as the paper did for Style et al.'s data."""
