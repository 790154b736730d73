# Fusion controllers `dea` (DEA + QP, fixed gains) and `at-dea` (DEA + QP + adaptive
# tuning): slung_env/control/fusion.py. The DEA gains come from dea.yaml unless a `dea:`
# mapping is given here. The QP projection reads the one safety configuration,
# safety.yaml (shared with the SafetyProjection wrapper); a `projection:` mapping here
# would override its fields for these controllers only. Unknown keys are errors.
adaptation:
  period_cycles: 10
# Vehicle-level thrust estimation (slung_env/control/thrust_estimation.py, robust.py): each
# UAV's thrust gain from its accelerometer, the measured tension and its motor state; the
# commands are divided by it and the QP's thrust cap follows it. Off for the paper's `dea`
# and `at-dea`; the `at-dea-robust` controller turns it on.
thrust_estimation:
  enabled: false
  time_constant_s: 0.1
  # at-dea-robust tracks the reference through a centred 0.15 s moving average (C5 instead
  # of C4 at move onsets: no step in the thrust-rate feed-forward; docs/robustness.md 6).
  reference_smoothing_s: 0.075
