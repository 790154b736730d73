"""The quasi-static feasibility envelope: physics, verdicts and messages (design §13)."""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from slung_env.model.params import LimitParams, SystemParams
from slung_env.model.payload_dynamics import PayloadLayerModel
from slung_env.scenarios import PayloadReference, formation_reference, make_reference
from slung_env.scenarios.feasibility import (
    MIN_CHECK_RATE_HZ,
    FeasibilityEnvelope,
    InfeasibleReferenceError,
    check_reference,
    check_times,
    require_feasible,
)
from slung_env.scenarios.path_references import LissajousReference

PARAMS = SystemParams()
E3 = np.array([0.0, 0.0, 1.0])


def quasi_static(derivs: np.ndarray, params: SystemParams) -> dict[str, np.ndarray]:
    """Test oracle, one sample: formation, tension and thrusts written out in numpy."""
    q, dq, ddq = formation_reference(derivs, params)
    acc = derivs[2]
    force = params.payload.mass_kg * (acc + params.gravity_m_s2 * E3)
    tension = np.linalg.norm(force) / np.linalg.norm(q[0] + q[1])
    u = np.array([params.uav_mass_kg[i] * (acc + params.cable_length_m[i] * ddq[i]
                                           + params.gravity_m_s2 * E3) + tension * q[i]
                  for i in range(2)])
    return {"q": q, "dq": dq, "ddq": ddq, "tension": tension, "u": u}


@pytest.mark.parametrize("name, t", [("figure8", 2.3), ("figure8", 9.1), ("staircase", 5.4),
                                     ("staircase", 37.7)])
@pytest.mark.parametrize("lengths", [(1.0, 1.0), (1.05, 0.95)])
def test_quasi_static_thrusts_fly_the_reference_in_the_payload_model(name, t, lengths) -> None:
    """With u from the envelope's formula and the cables on the formation, the reduced model
    (design §2) gives the reference acceleration, the formation's ddq and equal tensions T."""
    params = PARAMS.replace(cables=dataclasses.replace(PARAMS.cables, length_m=lengths))
    d = make_reference(name).sample(t)
    qs = quasi_static(d, params)
    model = PayloadLayerModel(params)
    w = np.cross(qs["q"], qs["dq"])
    acc = model.payload_acceleration(qs["q"], w, qs["u"])
    np.testing.assert_allclose(acc, d[2], atol=1e-9)
    np.testing.assert_allclose(model.tensions(qs["q"], w, qs["u"], acc), [qs["tension"]] * 2,
                               rtol=1e-9)
    dw = model.cable_angular_acceleration(qs["q"], w, qs["u"], acc)
    np.testing.assert_allclose(model.cable_direction_acceleration(qs["q"], w, dw), qs["ddq"],
                               atol=1e-9)


@pytest.mark.parametrize("ref", [make_reference("figure8"), make_reference("staircase"),
                                 LissajousReference(amplitude_m=(1.0, 0.5, 0.2),
                                                    phase_rad=(0.1, 0.2, 0.3), period_s=5.0,
                                                    frequency_ratio=1, num_periods=2.0,
                                                    ramp_s=3.0)], ids=lambda r: r.name)
def test_report_peaks_match_the_oracle_on_the_same_samples(ref: PayloadReference) -> None:
    report = check_reference(ref, PARAMS, FeasibilityEnvelope(check_rate_hz=80.0))
    times = check_times(ref.duration_s, 80.0)
    assert report.samples == times.size
    rows = [quasi_static(ref.sample(t), PARAMS) for t in times]
    u = np.array([r["u"] for r in rows])
    tension = np.array([r["tension"] for r in rows])
    cable = np.degrees(np.arccos(np.array([r["q"][:, 2] for r in rows])))
    tilt = np.degrees(np.arccos(u[..., 2] / np.linalg.norm(u, axis=2)))
    assert report.thrust_max_n == pytest.approx(np.linalg.norm(u, axis=2).max(), rel=1e-12)
    assert report.tilt_max_deg == pytest.approx(tilt.max(), rel=1e-9)
    np.testing.assert_allclose(report.cable_angle_range_deg, (cable.min(), cable.max()),
                               rtol=1e-9)
    np.testing.assert_allclose(report.tension_range_n, (tension.min(), tension.max()),
                               rtol=1e-12)


def test_hover_report_is_the_static_hover() -> None:
    report = check_reference(make_reference("hover"), PARAMS)
    u = PARAMS.hover_thrusts_w()
    assert report.feasible and report.describe() == "feasible"
    assert report.thrust_max_n == pytest.approx(np.linalg.norm(u[0]), rel=1e-12)
    assert report.tilt_max_deg == pytest.approx(math.degrees(math.atan2(abs(u[0, 0]), u[0, 2])))
    np.testing.assert_allclose(report.cable_angle_range_deg, (45.0, 45.0), atol=1e-9)
    np.testing.assert_allclose(report.tension_range_n, PARAMS.hover_tension_n, rtol=1e-12)
    assert report.acceleration_max_m_s2 == 0.0


def test_shipped_figure8_spans_the_band_spec_5_4_reports() -> None:
    """design §5.4: on the figure-eight the cable angle spans 24-67 deg, tensions 2.2-2.8 N."""
    report = check_reference(make_reference("figure8"), PARAMS)
    lo, hi = report.cable_angle_range_deg
    assert 23.5 < lo < 24.5 and 66.5 < hi < 67.5
    assert 2.1 < report.tension_range_n[0] < 2.3 and 2.7 < report.tension_range_n[1] < 2.9
    assert report.feasible


def test_check_times_cover_the_whole_path_at_the_rate() -> None:
    t = check_times(65.0, 50.0)
    assert t[0] == 0.0 and t[-1] == 65.0 and np.allclose(np.diff(t), 0.02)
    t = check_times(1.013, 50.0)
    assert t[-1] == 1.013 and np.diff(t).max() <= 0.02 + 1e-12


@pytest.mark.parametrize("overrides, limit, peak_range, time_range", [
    # x = 9 sin(pi t / 2): |a_x| peaks 22 m/s^2 at x = +-9 (t = 5, 7, ... s after the ramp).
    ({"amplitude_x_m": 9.0}, "cable_angle_max_deg", (100.0, 120.0), (4.9, 5.1)),
    ({"period_s": 1.0}, "tension_max_n", (20.0, 30.0), (0.0, 8.0)),
])
def test_infeasible_figure8_is_named_with_limit_peak_and_time(overrides, limit, peak_range,
                                                              time_range) -> None:
    ref = make_reference("figure8", **overrides)
    with pytest.raises(InfeasibleReferenceError) as info:
        require_feasible(ref, PARAMS, where="my.yaml")
    report = info.value.report
    v = next(v for v in report.violations if v.limit == limit)
    assert peak_range[0] < v.peak < peak_range[1] and time_range[0] <= v.time_s <= time_range[1]
    msg = str(info.value)
    assert msg.startswith("my.yaml: the figure8 reference is infeasible")
    assert f"{limit}: " in msg and f"{v.peak:.4g}" in msg and f"t = {v.time_s:.2f} s" in msg
    assert "allow_infeasible: true" in msg


def test_violation_time_and_peak_are_those_of_the_worst_sample() -> None:
    """A single move along x: the thrust peaks with the acceleration, at the move's
    sigma''-peak (tau ~ 0.28 of the move), and the report says so."""
    from slung_env.scenarios.path_references import WaypointsReference
    ref = WaypointsReference(waypoints_m=[(0, 0, 1.5), (3.0, 0, 1.5)], move_s=(2.0,),
                             hold_s=(1.0, 1.0))
    tight = dataclasses.replace(PARAMS, limits=LimitParams(thrust_max_n=17.0))
    report = check_reference(ref, tight, FeasibilityEnvelope(check_rate_hz=1000.0))
    v = next(v for v in report.violations if v.limit == "thrust_max_n")
    times = check_times(ref.duration_s, 1000.0)
    thrust = np.array([np.linalg.norm(quasi_static(ref.sample(t), tight)["u"], axis=1)
                       for t in times])
    k, i = np.unravel_index(np.argmax(thrust), thrust.shape)
    assert v.time_s == pytest.approx(times[k]) and v.peak == pytest.approx(thrust[k, i])
    assert v.what == f"thrust of UAV {i + 1}" and v.unit == "N"


def test_tracking_envelope_is_tighter_than_the_configured_limits() -> None:
    """An x-acceleration of ~4.2 m/s^2 tilts cable 1 to ~68 deg: inside the configured
    [20, 70] band, outside the tracking band [23, 67]."""
    ref = LissajousReference(amplitude_m=(1.45, 0.0, 0.0), period_s=3.7, num_periods=2.0,
                             ramp_s=4.0)
    configured = check_reference(ref, PARAMS)
    tracking = check_reference(ref, PARAMS, FeasibilityEnvelope.tracking())
    assert configured.feasible, configured.describe()
    assert not tracking.feasible
    assert {v.limit for v in tracking.violations} >= {"cable_angle_max_deg"}
    assert "[23, 67] deg" in tracking.describe()


class _Drop(PayloadReference):
    """At rest, then (from t = 1 s) the acceleration of free fall: no formation exists."""

    name = "drop"
    duration_s = 2.0
    metrics_start_s = 0.0

    def sample(self, t: float) -> np.ndarray:
        out = np.zeros((5, 3))
        out[0] = (0.0, 0.0, 1.5)
        if t >= 1.0:
            out[2, 2] = -PARAMS.gravity_m_s2
        return out


def test_free_fall_is_reported_as_formation_undefined() -> None:
    report = check_reference(_Drop(), PARAMS)
    assert [v.limit for v in report.violations] == ["formation"]
    assert report.violations[0].time_s == pytest.approx(1.0)
    assert "no quasi-static formation" in report.describe()


@settings(max_examples=30, deadline=None)
@given(frac=st.floats(0.5, 1.0), tilt=st.one_of(st.none(), st.floats(5.0, 85.0)),
       margin=st.floats(0.0, 20.0), rate=st.floats(MIN_CHECK_RATE_HZ, 400.0))
def test_verdict_is_the_definition(frac, tilt, margin, rate) -> None:
    """Feasible exactly when every reported extreme is inside the envelope."""
    env = FeasibilityEnvelope(thrust_fraction=frac, tilt_max_deg=tilt,
                              cable_angle_margin_deg=margin, check_rate_hz=rate)
    lim = PARAMS.limits
    report = check_reference(make_reference("figure8"), PARAMS, env)
    inside = (report.thrust_max_n <= frac * lim.thrust_max_n
              and report.tilt_max_deg <= (lim.tilt_max_deg if tilt is None else tilt)
              and report.cable_angle_range_deg[0] >= lim.cable_angle_min_deg + margin
              and report.cable_angle_range_deg[1] <= lim.cable_angle_max_deg - margin
              and lim.tension_min_n <= report.tension_range_n[0]
              and report.tension_range_n[1] <= lim.tension_max_n)
    assert report.feasible == inside


@pytest.mark.parametrize("kw, field", [
    ({"thrust_fraction": 0.0}, "thrust_fraction"),
    ({"thrust_fraction": 1.2}, "thrust_fraction"),
    ({"tilt_max_deg": 90.0}, "tilt_max_deg"),
    ({"cable_angle_margin_deg": -1.0}, "cable_angle_margin_deg"),
    ({"check_rate_hz": 20.0}, r"check_rate_hz must be in \[50"),
])
def test_bad_envelope_names_the_field(kw, field) -> None:
    with pytest.raises(ValueError, match=re.compile(field)):
        FeasibilityEnvelope(**kw)
