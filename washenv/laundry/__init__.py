"""SpinControl's physics beyond the multibody: the water the spin extracts
(:mod:`~washenv.laundry.water`), the wet laundry whose masses fall as it does, and what
tumbling does to its lumps (:mod:`~washenv.laundry.wet_laundry`)."""

from washenv.laundry.water import ExtractionParams, equilibrium_rmc, g_level
from washenv.laundry.wet_laundry import Laundry, RedistributionParams

__all__ = ["ExtractionParams", "Laundry",
           "RedistributionParams", "equilibrium_rmc", "g_level"]
