"""Tiny helpers that write JSBSim function trees (used by the gen_*.py authoring scripts)."""

from __future__ import annotations


def prop(p: str) -> str:
    return f"<property>{p}</property>"


def val(v: float) -> str:
    return f"<value>{v:.9g}</value>"


def fn(name: str, body: str, comment: str = "") -> str:
    c = f"    <!-- {comment} -->\n" if comment else ""
    return f"{c}    <fcs_function name=\"{name}\">\n      <function>{body}</function>\n    </fcs_function>\n"


def first_order(state: str, cmd: str, tau: str, slew: str, lo: str, hi: str, comment: str) -> str:
    """Exact first-order lag with a slew limit and position limits, as two fcs_functions:

        x_k = clip(x_{k-1} + clip((1 - exp(-dt/tau)) (cmd - x_{k-1}), +-slew dt), lo, hi)

    The state is a plain property (``state``), so the plant can set it directly (e.g. to start
    an air-start with the motors already at the commanded speed). With dt = 0 (JSBSim's run_ic)
    the state does not move. ``tau``/``slew``/``lo``/``hi`` are XML snippets (property or value).
    """
    dt = prop("simulation/dt")
    step = (f"<product><difference>{val(1)}<exp><quotient><product>{val(-1)}{dt}</product>"
            f"<max>{tau}{val(1e-4)}</max></quotient></exp></difference>"
            f"<difference>{prop(cmd)}{prop(state + '-prev')}</difference></product>")
    limited = (f"<max><min>{step}<product>{slew}{dt}</product></min>"
               f"<product>{val(-1)}{slew}{dt}</product></max>")
    return (fn(f"{state}-prev", prop(state), comment)
            + fn(state, f"<min><max><sum>{prop(state + '-prev')}{limited}</sum>{lo}</max>{hi}</min>"))
