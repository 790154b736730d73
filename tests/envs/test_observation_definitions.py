"""Every observation entry of real rollouts against its documented definition
(``definitions``), named through the env's observation layout."""

import definitions as d
import numpy as np
import pytest

from slung_env.envs.observation import OBS

#: The documented order and sizes (``slung_env.envs.observation`` table, docs/tasks.md
#: index table; the tracking entries of ``SlungLoadTrackingEnv``'s docstring, then the
#: error integral and the external-force estimate).
BASE_ENTRIES = (("payload_pos_error", 3), ("payload_vel_error", 3), ("reference_acc", 3),
                ("cable_dir_0", 3), ("cable_dir_1", 3), ("cable_rate_0", 3),
                ("cable_rate_1", 3), ("uav_z_axis_0", 3), ("uav_x_axis_0", 3),
                ("uav_z_axis_1", 3), ("uav_x_axis_1", 3), ("uav_body_rate_0", 3),
                ("uav_body_rate_1", 3), ("tension_0", 1), ("tension_1", 1),
                ("last_action_0", 3), ("last_action_1", 3))
TRACKING_ENTRIES = (*((f"lookahead_{h:g}s", 3) for h in d.LOOKAHEAD_S), ("reference_vel", 3))
INTEGRAL_ENTRIES = (("payload_pos_error_integral", 3),)
FORCE_ENTRIES = (("external_force_payload", 3), ("external_force_uav_0", 3),
                 ("external_force_uav_1", 3))


def _layout(run):
    env = run.env.unwrapped
    return env.v1.layout if hasattr(env, "v1") else OBS


def _documented_entries(run):
    spec = getattr(run.env.unwrapped.config, "observation", None)
    if spec is None:
        return BASE_ENTRIES
    return (*BASE_ENTRIES, *TRACKING_ENTRIES, *(INTEGRAL_ENTRIES if spec.error_integral else ()),
            *(FORCE_ENTRIES if spec.external_force else ()))


def _expected(run):
    """The observation of each record by entry name, from the measured states."""
    env = run.env.unwrapped
    core = env.core
    acted = d.core_actions(run)
    spec = getattr(env.config, "observation", None)
    if spec is not None and spec.error_integral:
        integrals = d.error_integrals([r.measured.payload_pos_w
                                       - core.reference.sample(r.time_s)[0]
                                       for r in run.records])
    if spec is not None and spec.external_force:
        forces = d.external_forces([r.measured for r in run.records], core.params)
    for k, rec in enumerate(run.records):
        want = d.base_observation(rec.measured, core.reference.sample(rec.time_s), acted[k],
                                  core.params)
        if spec is not None:
            if spec.kind in ("formation", "formation_rates"):
                want = d.make_formation_relative(want, rec.measured, core.reference,
                                                 rec.time_s, core.params,
                                                 rates=spec.kind == "formation_rates")
            want.update(d.lookahead(core.reference, rec.time_s, rec.measured))
            if spec.error_integral:
                want["payload_pos_error_integral"] = integrals[k]
            if spec.external_force:
                for j, (name, _) in enumerate(FORCE_ENTRIES):
                    want[name] = forces[k][3 * j:3 * j + 3]
        yield k, rec, want


@pytest.mark.parametrize("case", sorted(d.CASES))
def test_layout_is_the_documented_one(case):
    run = d.rollout(case)
    layout = _layout(run)
    assert [(f.name, f.size) for f in layout.fields] == list(_documented_entries(run))
    assert run.env.observation_space.shape == (layout.size,)
    assert run.records[0].obs.shape == (layout.size,)


@pytest.mark.parametrize("case", sorted(d.CASES))
def test_observation_entries_match_their_definitions(case):
    run = d.rollout(case)
    layout = _layout(run)
    for k, rec, want in _expected(run):
        assert set(want) == set(layout.names())
        for field in layout.fields:
            np.testing.assert_allclose(
                rec.obs[field.start:field.stop], np.asarray(want[field.name]).ravel(),
                rtol=1e-5, atol=2e-5, err_msg=f"{case} step {k}: {field.name}")


def test_observations_are_exercised():
    """The comparisons can fail: the observed state is noisy (measured != true), the
    formation-relative entries differ from the absolute ones, the lookahead horizons see
    different reference points, and the history entries move."""
    noisy = moved_formation = spread = grew = 0.0
    for case in sorted(d.CASES):
        run = d.rollout(case)
        core = run.env.unwrapped.core
        for rec in run.records[1::10]:
            noisy = max(noisy, float(np.abs(rec.measured.payload_pos_w
                                            - rec.state.payload_pos_w).max()))
            base = d.base_observation(rec.measured, core.reference.sample(rec.time_s),
                                      np.zeros(6), core.params)
            rel = d.make_formation_relative(base, rec.measured, core.reference, rec.time_s,
                                            core.params, rates=True)
            moved_formation = max(moved_formation, *(
                float(np.abs(rel[n] - base[n]).max())
                for n in ("cable_dir_0", "cable_rate_1", "uav_z_axis_0", "tension_1",
                          "uav_body_rate_0")))
            ahead = d.lookahead(core.reference, rec.time_s, rec.measured)
            spread = max(spread, float(np.abs(ahead["lookahead_1s"]
                                              - ahead["lookahead_0.5s"]).max()))
        if getattr(run.env.unwrapped.config, "observation", None) is not None:
            last = run.records[-1].obs
            layout = run.env.unwrapped.v1.layout
            if "payload_pos_error_integral" in layout.names():
                grew = max(grew, float(np.abs(last[layout.slice("payload_pos_error_integral")])
                                       .max()))
    assert noisy > 1e-3
    assert moved_formation > 1e-2
    assert spread > 1e-2
    assert grew > 1e-3
