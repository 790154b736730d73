# Fusion controllers `dea` (DEA + QP, fixed gains) and `at-dea` (DEA + QP + adaptive
# tuning): slung_env/control/fusion.py. The DEA gains come from dea.yaml unless a `dea:`
# mapping is given here. Unknown keys are errors.
projection:
  backend: piqp
  facets: 8
  # Cable-angle band CBF ddh + k1 dh + k0 h >= 0: a double pole at -15/s. The nominal
  # figure-eight passes within 3-4 deg of the [20, 70] deg band at ~1 rad/s; with the
  # softer (25, 10) the QP corrected 86 % of its cycles and the loop diverged, with
  # (100, 20) 5.9 % of cycles and max |e_z| 0.106 m; with (225, 30) it stays inactive
  # on the nominal scenarios and engages only close to the band edges.
  cbf_k0_per_s2: 225.0
  cbf_k1_per_s: 30.0
adaptation:
  period_cycles: 10
# Vehicle-level thrust estimation (slung_env/control/thrust_estimation.py, robust.py): each
# UAV's thrust gain from its accelerometer, the measured tension and its motor state; the
# commands are divided by it and the QP's thrust cap follows it. Off for the paper's `dea`
# and `at-dea`; the `at-dea-robust` controller turns it on.
thrust_estimation:
  enabled: false
  time_constant_s: 0.1
