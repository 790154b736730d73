# Fusion controllers `dea` (DEA + QP, fixed gains) and `at-dea` (DEA + QP + adaptive
# tuning): slung_env/control/fusion.py. The DEA gains come from dea.yaml unless a `dea:`
# mapping is given here. The QP projection reads the one safety configuration,
# safety.yaml (shared with the SafetyProjection wrapper); a `projection:` mapping here
# would override its fields for these controllers only. Unknown keys are errors.
adaptation:
  period_cycles: 10
