# DEA nominal controller (design §5): slung_env.control.dea.DEAConfig.
# Unknown keys are errors. Poles in 1/s; complex poles as strings ("-3+1j"), in conjugate pairs.
#
# Payload axes x, y, z. Four poles give the paper's law, e'''' + k3 e''' + k2 e'' + k1 e' +
# k0 e = 0; a fifth pole adds integral action on the position error (here the slow -0.5/s),
# which removes the steady offset that a model mismatch leaves in the model-based error chain
# (MuJoCo, 0.45 kg payload modelled as 0.32 kg: z RMSE 0.76 m without, 0.08 m with). One list
# applies to all three axes; a list of three lists sets x, y, z separately.
#
# Tuned in MuJoCo (1 kHz physics, 30 rad/s attitude loop, 20 ms motor lag, body-rate
# feed-forward on). The figure-eight is the hard case: at its low-thrust instants (~10 N per
# UAV) the rotors saturate and the attitude loop lags. With these values a 60 s figure-eight
# settles to a periodic 0.012-0.013 m RMSE per axis (staircase 0.004 m); neighbours checked
# stable: payload 1.8-2.2/s, integral 0.4-0.6/s, cable 1.7-2.0/s. Faster cable poles (>= 2.5/s)
# with integral action, or payload poles >= 3/s, drift or diverge on long figure-eights.
payload_poles_per_s: [-0.5, -2.0, -2.4, -2.8, -3.2]
# Cable outputs q_2x, q_2y and the sixth output q_1x (e'' + c1 e' + c0 e = 0).
cable_poles_per_s: [-2.0, -2.6]
# "q1x": square 6x6 decoupling (no zero dynamics). "none": the paper's 5x6 pseudo-inverse,
# whose internal mode (the load split between the cables) is unstable; ablation only.
sixth_output: q1x
# reset(state): "static" (model acceleration zero at the measured cables) or "thrust"
# (from the measured thrust vectors).
extension_init: static
# Thrust-rate feed-forward (ControlOutput.thrust_rate_w): the law re-evaluated this far ahead
# along the model flow driven by the measured ("measured") or commanded ("commanded") thrust.
thrust_rate_step_s: 1.0e-5
thrust_rate_flow: measured
# Singular configurations: ok=False and the last good command below these margins.
min_cable_elevation_deg: 5.0
min_cable_separation_deg: 5.0
min_decoupling_det: 0.05
min_model_tension_n: 0.05
min_reference_accel_m_s2: 0.5
