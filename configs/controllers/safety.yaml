# The one safety configuration (design §6): slung_env.safety.ProjectionConfig.
# Every default of ProjectionConfig is read from this file, so the fusion controllers
# (`dea`, `at-dea`), the env's SafetyProjection wrapper, shielded saved policies and a bare
# SafetyProjector(params) all enforce the same constraint set. The physical limits (thrust,
# tilt, tension, cable-angle band) are not here: they come from SystemParams.limits.
# Unknown keys are errors; every field must be present. History: docs/safety.md.
backend: piqp            # "piqp" (interior point, the design's default) or "daqp"
facets: 8                # tilt-cone facets of the thrust polyhedron (>= 3)
cap_rings: 1             # vertex rings of the polyhedral thrust cap (>= 1)
cap_facets: 4            # facets per cap ring (>= 3; null: = facets)
rho: 1000.0              # slack weight (1 N of slack costs sqrt(rho) N of correction, H = I)
weights: [1.0, 1.0, 1.0] # default diagonal of H (x, y, z, both UAVs), on N^2
cbf: true                # cable-angle band ECBF rows
# Cable-angle band ECBF ddh + k1 dh + k0 h >= 0: a double pole at -15/s.
cbf_k0_per_s2: 225.0
cbf_k1_per_s: 30.0
tension_max_hard: true   # T_i <= T_max hard (design §6) or soft
skip_if_feasible: true   # return an already-feasible command without calling the solver
eps_abs: 1.0e-9          # solver tolerance on the scaled problem
eps_gap: 1.0e-8          # piqp duality-gap tolerance (scaled)
refine: daqp             # after piqp: "daqp" or "none" (ProjectionConfig)
daqp_first: true         # piqp backend: daqp first, piqp (+ refine) only if daqp fails
max_iter: 100            # solver iterations per fallback stage
feasibility_tol_n: 1.0e-6  # hard-row violation (N) above which an answer is rejected
active_tol_n: 1.0e-6     # a row is reported active when g_r - s_r >= -active_tol_n (N)
invalid_input: raise     # "raise" (ValueError naming the field) or "fallback"
notes: >
  CBF gains: the nominal figure-eight passes within 3-4 deg of the [20, 70] deg band at
  ~1 rad/s. With (25, 10) the controller's QP corrected 86 % of its cycles and the loop
  diverged, with (100, 20) 5.9 % and max |e_z| 0.106 m; with (225, 30) the QP stays
  inactive on the nominal scenarios and engages only close to the band edges. Until
  2026-12 the shield used (25, 10) while the controller used (225, 30): a shielded env over
  a zero residual terminated on the figure-eight (docs/safety.md).
  Cap facets: with 4 the worst-direction thrust limit is 0.889 f_max (0.930 with 8;
  vertical thrust keeps f_max either way) and piqp solves ~10 % faster (8 rows fewer).
