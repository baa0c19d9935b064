"""contactst.theory: the closed-form limits (Xu, Jagota & Hui 2014), plain functions.

All arguments and results are dimensionless: w = W_ad/(mu R), s = sigma/(mu R),
lengths over R.
"""

from .closed_forms import (jkr_contact_radius, jkr_depth, jkr_depth_from_w, jkr_work,
                           jkr_sphere_depth, jkr_sphere_work,
                           liquid_contact_radius, liquid_depth, style_depth, style_contact_radius,
                           tabor_parameter)
from .under_load import (jkr_approach, jkr_load, jkr_pull_off_displacement, jkr_pull_off_load,
                         liquid_pull_off)

__all__ = ["jkr_contact_radius", "jkr_depth", "jkr_depth_from_w", "jkr_work",
           "jkr_sphere_depth", "jkr_sphere_work",
           "liquid_contact_radius", "liquid_depth", "style_depth", "style_contact_radius",
           "tabor_parameter", "jkr_load", "jkr_approach", "jkr_pull_off_load",
           "jkr_pull_off_displacement", "liquid_pull_off"]
