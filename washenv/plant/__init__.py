"""The PyBullet plant: world, suspension force laws, actuator and ground truth."""

from washenv.plant.plant import Plant, PlantState, PlantUnstable

__all__ = ["Plant", "PlantState", "PlantUnstable"]
