"""The damper bank: each level's friction force limit, per side, and when there is none.

The one place that knows which modes take the dampers' friction away: released dampers
(``damper.mode = "released"``) have none at any level, and a locked suspension
(``sim.suspension_locked``: the tub welded to the cabinet) exerts none. The plant takes
the force limits of every physics step from :meth:`DamperBank.applied`; the paper's
walking index (eq. 19) reads :meth:`DamperBank.commanded`, the forces the levels ask
for, which a locked suspension still commands.
"""

from __future__ import annotations

from washenv.params import DamperParams, SimParams

#: No friction on either side (N; left, right): released dampers, as while settling.
RELEASED: tuple[float, float] = (0.0, 0.0)


class DamperBank:
    """Level -> per-side friction force limit (N), looked up in tables built once."""

    __slots__ = ("_applied_left", "_applied_right", "_commanded_left", "_commanded_right")

    def __init__(self, damper: DamperParams, sim: SimParams) -> None:
        left = tuple(float(f) for f in damper.left_forces)
        right = tuple(float(f) for f in damper.right_forces)
        if damper.mode == "released":
            left = (RELEASED[0],) * len(left)
            right = (RELEASED[1],) * len(right)
        self._commanded_left, self._commanded_right = left, right
        if sim.suspension_locked:
            left = (RELEASED[0],) * len(left)
            right = (RELEASED[1],) * len(right)
        self._applied_left, self._applied_right = left, right

    def applied(self, levels: tuple[int, int]) -> tuple[float, float]:
        """The force limits (left, right) the dampers act with at ``levels``."""
        return self._applied_left[levels[0]], self._applied_right[levels[1]]

    def commanded(self, levels: tuple[int, int]) -> tuple[float, float]:
        """The force limits (left, right) ``levels`` command: Table 1 (or the preset's
        tables) unless the dampers are released."""
        return self._commanded_left[levels[0]], self._commanded_right[levels[1]]
