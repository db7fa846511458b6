"""The slipstreams that wash an airframe's control surfaces (Eq. 61, Sect. 4.1.2): which thruster washes
which surface, the hover floor, and the 2 Hz low-pass filter of each source — the state an allocator
carries from one step to the next for its surfaces.

A *source* is a rotor named by a surface's ``slipstream_rotor`` (the tailsitter's elevon 3 ← thruster 1,
elevon 4 ← thruster 2), else the flapping wing; surfaces washed by the same source share its filter.
Per step: :meth:`Slipstreams.step` advances every filter by ``dt`` (input held since the last call, exact
ZOH) and returns each surface's slipstream floored at the hover value; :meth:`Slipstreams.feed` sets the
next inputs from the commanded thrusts.
"""

from __future__ import annotations

import math
from typing import Sequence

from ..airframe import RHO_SEA_LEVEL_KG_M3, Airframe
from ..frames import GRAVITY_M_S2
from .actuators import SecondOrderLowPass, hover_slipstream_floor, slipstream_speed


class Slipstreams:
    """Sources, floors and filters of one airframe (``output_index``: output name → output index)."""

    def __init__(self, af: Airframe, output_index: dict[str, int]):
        fl = af.flapper
        sources: list[str] = []
        surf_src = []
        for s in af.surfaces:
            src = s.slipstream_rotor or (fl.name if fl is not None else None)
            if src is None:
                raise ValueError(f"{af.source_path}: surface {s.name!r} has no slipstream source")
            if src not in sources:
                sources.append(src)
            surf_src.append(sources.index(src))
        rotor_index = {r.name: k for k, r in enumerate(af.rotors)}
        n_thr = len(af.rotors) if af.rotors else 1
        self.n_thrusters = n_thr  # the floor shares m g among the thrusters (Sect. 4.1.2)
        self.surface_source = tuple(surf_src)  # per surface: its source
        self.source_out = tuple(output_index[s] for s in sources)  # per source: its output
        self.source_rotor = tuple(rotor_index.get(s) for s in sources)  # per source: rotor index or None
        self.area = tuple(af.propeller.disk_area_m2 if s in rotor_index else math.pi * fl.stroke_radius_m ** 2
                          for s in sources)
        self.floor = tuple(hover_slipstream_floor(af.mass_kg, n_thr, a, GRAVITY_M_S2) for a in self.area)
        self.two_over_rho_a = tuple(2.0 / (RHO_SEA_LEVEL_KG_M3 * a) for a in self.area)
        self.filters = [SecondOrderLowPass() for _ in sources]
        self.inputs = [0.0] * len(sources)

    def __len__(self) -> int:
        return len(self.filters)

    def hover(self) -> tuple[float, ...]:
        """Per surface, the floor: Eq. (61) at hover (``v_bl = 0``, thrust ``m g / n_thrusters``)."""
        return tuple(self.floor[k] for k in self.surface_source)

    def source_rotor_of(self, k: int) -> int | None:
        """Index (``airframe.rotors`` order) of the rotor washing surface ``k``; None for the flapping wing."""
        return self.source_rotor[self.surface_source[k]]

    def model(self, k: int) -> tuple[float, float]:
        """``(v_floor, 2/(ρA))`` of surface ``k``'s source: Eq. (61) is ``v_s² = v_bl² + 2T/(ρA)``, bounded
        below by the hover slipstream ``v_floor`` (Sect. 4.1.2)."""
        src = self.surface_source[k]
        return self.floor[src], self.two_over_rho_a[src]

    def steady(self, k: int, source_thrust: float, v_bl: float) -> float:
        """Surface ``k``'s slipstream once the filter settles on a source thrust (Eq. 61, floored)."""
        floor, c = self.model(k)
        v2 = v_bl * v_bl + (source_thrust if source_thrust > 0.0 else 0.0) * c
        return max(floor, math.sqrt(v2))

    def start(self, v_bl: float, thrust_per_source: float) -> None:
        """Every filter at rest at the slipstream of the same thrust (floored)."""
        for k, filt in enumerate(self.filters):
            v = max(self.floor[k], slipstream_speed(v_bl, thrust_per_source, self.area[k]))
            self.inputs[k] = v
            filt.reset(v)

    def step(self, dt: float) -> tuple[float, ...]:
        """Advance the filters by ``dt`` (s); per surface, the filtered slipstream floored at hover."""
        v_src = [filt.step(u, dt) for filt, u in zip(self.filters, self.inputs)]
        floor = self.floor
        return tuple([v_src[k] if v_src[k] > floor[k] else floor[k] for k in self.surface_source])

    def feed(self, v_bl: float, thrusts: Sequence[float]) -> None:
        """Next filter inputs: Eq. (61) with each source's commanded thrust (N), floored."""
        v2 = v_bl * v_bl
        for k, t in enumerate(thrusts):
            v = math.sqrt(v2 + (t if t > 0.0 else 0.0) * self.two_over_rho_a[k])
            self.inputs[k] = v if v > self.floor[k] else self.floor[k]
