# Cascaded PD baseline (slung_env/control/pd.py), chosen by
# `python experiments/pd_tuning/tune_pd.py --out configs/controllers/pd.yaml`: best of a
# 108-point grid on a tuning set that is not an evaluation scenario (score 0.1262 m).
payload_kp_per_s2:
- 2.25
- 2.25
- 3.8025
payload_kd_per_s:
- 3.3
- 3.3
- 4.29
uav_kp_n_m: 60.0
uav_kd_n_s_m: 8.0
