"""contactst._fit: work of adhesion W and surface tension sigma from measured
beads (radius R, depth d and/or contact radius a), by least squares on the
FE surface of contactst._query, as the paper did for Style et al.'s data."""

from .api import BadData, FitError, FitResult, fit, load_beads

__all__ = ["fit", "FitResult", "FitError", "BadData", "load_beads"]
