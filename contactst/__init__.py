"""contactst: adhesive contact of a rigid sphere on a soft solid with surface tension."""

__version__ = "0.1.0"
