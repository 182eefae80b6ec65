"""SpinControl's physics beyond the multibody: the wet laundry, the water the spin
extracts from it, its masses falling as it does, and what tumbling does to its lumps
(:mod:`~washenv.laundry.wet_laundry`)."""

from washenv.laundry.wet_laundry import (
    ExtractionParams,
    Laundry,
    RedistributionParams,
    equilibrium_rmc,
    g_level,
)

__all__ = ["ExtractionParams", "Laundry",
           "RedistributionParams", "equilibrium_rmc", "g_level"]
