"""The plant's physics: the JSBSim model stepped at the physics rate (``model``), its records (``records``: the
config, the truth), its loading and property access (``jsbsim_io``), the initial condition (``initial``), the
model's own validation (``model_check``), the model-mismatch knobs (``params``), level-flight trim (``trim``) and
wind (``wind``). No sockets here (STYLE example 9): the bridges in ``plant.hil`` and ``plant.pixhawk`` move its
data."""
