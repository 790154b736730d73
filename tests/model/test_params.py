"""Parameter validation: errors name the field and the allowed range."""

import dataclasses

import numpy as np
import pytest

from slung_env.model.params import (
    CableParams,
    InnerLoopParams,
    LimitParams,
    QuadrotorParams,
    RateParams,
    SystemParams,
    from_dict,
)


@pytest.mark.parametrize("factory, match", [
    (lambda: QuadrotorParams(mass_kg=-1.5), r"QuadrotorParams.mass_kg must be a finite number > 0"),
    (lambda: QuadrotorParams(inertia_kg_m2=(1, 0, 1)), r"QuadrotorParams.inertia_kg_m2"),
    (lambda: QuadrotorParams(rotor_thrust_max_n=0.0), r"rotor_thrust_max_n"),
    (lambda: CableParams(length_m=(1.0, 0.0)), r"CableParams.length_m"),
    (lambda: CableParams(length_m=(1.0, float("nan"))), r"CableParams.length_m"),
    (lambda: RateParams(physics_hz=1000, control_hz=300), r"whole multiple of control_hz"),
    (lambda: RateParams(control_hz=0), r"RateParams.control_hz"),
    (lambda: RateParams(physics_hz=1000.5), r"RateParams.physics_hz must be an integer"),
    (lambda: LimitParams(tilt_max_deg=95), r"LimitParams.tilt_max_deg must be in \(0, 90\)"),
    (lambda: LimitParams(tension_max_n=0.1), r"LimitParams.tension_max_n"),
    (lambda: InnerLoopParams(k_rate_per_s=(1, 1, -1)), r"InnerLoopParams.k_rate_per_s"),
    (lambda: SystemParams(gravity_m_s2=0), r"SystemParams.gravity_m_s2"),
])
def test_invalid_values_name_the_field(factory, match):
    with pytest.raises(ValueError, match=match):
        factory()


def test_defaults_match_spec():
    p = SystemParams()
    assert p.uavs[0].mass_kg == 1.5 and p.payload.mass_kg == 0.32
    assert p.cable_length_m.tolist() == [1.0, 1.0]
    assert p.rates.substeps == 5
    np.testing.assert_allclose(p.hover_cable_dirs, [[-0.70710678, 0, 0.70710678],
                                                    [0.70710678, 0, 0.70710678]])
    np.testing.assert_allclose(p.hover_tension_n, 2.2197, atol=1e-4)
    assert LimitParams.paper_band().cable_angle_min_deg == 30.0


def test_from_dict_round_trip_and_unknown_keys():
    p = from_dict({"payload": {"mass_kg": 0.45}, "uavs": {"mass_kg": 1.2},
                   "cables": {"length_m": [0.9, 1.1]}})
    assert p.payload.mass_kg == 0.45 and p.uavs[1].mass_kg == 1.2
    assert p.cables.length_m == (0.9, 1.1)
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['masss_kg'\]"):
        from_dict({"payload": {"masss_kg": 0.45}})
    with pytest.raises(ValueError, match="unknown key"):
        from_dict({"wind": 3})


def test_params_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        SystemParams().gravity_m_s2 = 1.0  # type: ignore[misc]
