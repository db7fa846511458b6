"""The MAVLink parameter protocol of the software Pixhawk (PARAM_REQUEST_LIST, PARAM_REQUEST_READ, PARAM_SET),
on the parameter store :class:`plant.pixhawk.params.ParamStore`. INT32 values travel bytewise, as PX4 sends them;
an INT32 sent C-cast (4.0 for 4) is accepted when it is a valid value. Every PARAM_SET of a known parameter is
answered with the value now in force, changed or not; an unknown name is counted and announced."""

from __future__ import annotations

import math

from plant.pixhawk.params import INT32, ParamError, decode_value


def param_name(raw) -> str:
    if isinstance(raw, bytes):
        raw = raw.decode(errors="replace")
    return raw.split("\x00", 1)[0]


class ParamProtocol:
    """``announce(text, severity, key=None, every_s=1.0)`` sends a STATUSTEXT; ``stats`` counts
    (``params_unknown``, ``params_rejected``)."""

    def __init__(self, params, *, announce, stats):
        self._params, self._announce, self._stats = params, announce, stats

    def send_list(self, link) -> None:
        params = self._params
        for name in params.order:
            link.send(params.value_message(name))

    def read(self, msg, link) -> None:
        params = self._params
        name = param_name(msg.param_id)
        if msg.param_index >= 0:
            name = params.order[msg.param_index] if msg.param_index < len(params.order) else ""
        if self._known(name):
            link.send(params.value_message(name))

    def set(self, msg, link) -> None:
        params = self._params
        name = param_name(msg.param_id)
        if not self._known(name):
            return
        ptype = params.defs[name].ptype
        try:
            try:
                params.set(name, decode_value(msg.param_value, ptype))
            except ParamError:
                if ptype != INT32 or not math.isfinite(msg.param_value):
                    raise
                params.set(name, msg.param_value)
        except ParamError as e:
            self._stats.params_rejected += 1
            self._announce(f"Param rejected: {e}"[:50], "warning")
        link.send(params.value_message(name))  # the value now in force, changed or not

    def _known(self, name: str) -> bool:
        if name in self._params:
            return True
        self._stats.params_unknown += 1
        self._announce(f"Unknown parameter {name[:16]}", "warning", key="param_unknown", every_s=0.2)
        return False
