"""DEA nominal controller of the payload layer (design §5, paper 3.2.1).

Design
------
*Dynamic extension* on the tension-scalar channels ``mu_i = q_i.u_i + m_i L_i |w_i|^2``
(so ``ddP_L = -g e3 + S^-1 sum_i mu_i q_i``), with controller states ``(mu_i, dmu_i)``
and virtual inputs ``nu_i = ddmu_i``; the other inputs are the perpendicular thrust
components ``u_i,perp`` (two tangent components per cable). The thrust sent out is
``u_i = (mu_i - m_i L_i |w_i|^2) q_i + u_i,perp``.

*Outputs* ``y = [P_L (r=4,4,4); q_2x, q_2y (r=2,2); q_1x (r=2)]``. The paper's five
outputs leave one input direction (the load split between the cables) to a 5x6
pseudo-inverse, and that internal mode is unstable (design §5.2; ``sixth_output="none"``
reproduces it and the tests show it failing). The **sixth output q_1x** makes the
decoupling matrix square; the relative degrees then add up to 18 = the dimension of the
extended state (P_L, dP_L: 6; q_i, w_i on TS^2: 8; mu_i, dmu_i: 4), i.e. the extended
system is fully feedback linearised and has **no zero dynamics** left. The decoupling
matrix is block triangular; it is invertible iff cable 2 is not horizontal (q_2z != 0),
q_1 is not along e_x, ``det[q_1, q_2, n_1] != 0`` with ``n_1 = unit(e_x x q_1)``
(non-collinear cables, formation plane not containing n_1) and the model tension of
cable 1 is non-zero. Those margins are checked every cycle.

*References*: payload reference (5,3) from ``reference.sample(t)`` (analytic
derivatives); cable references from the quasi-static formation of design §5.4 (the hover
formation rotated by the minimal rotation taking e3 to ``F_ref / |F_ref|``,
``F_ref = m_L (a_ref + g e3)``), with derivatives from the reference jerk and snap.

*Error dynamics*: ``e = y_ref - y``; per channel of relative degree r,
``e^(r) + k_{r-1} e^(r-1) + ... + k_0 e = 0`` with the coefficients of
``prod_j (s - p_j)`` for the configured poles (``nu = K_e z + y_ref^(r)``). Optionally
(a fifth payload pole, the default config) the payload channels get integral action,
``... + k_0 e + k_I int(e) = 0``: the error chain uses the *model* acceleration and jerk,
so without it a model mismatch leaves a large static offset. Higher output derivatives
are exact Lie derivatives along the extended state (closed form, ``dea_kernels``;
checked against sympy and the model in the tests), never finite differences.

*Discrete implementation*: at each control cycle the law is evaluated with the current
controller state, the thrust is output, and ``(mu, dmu, int e)`` are advanced by one
control period (exactly for ``nu`` held constant). ``continuous_law`` is the same law in
continuous time (for integrating the closed loop with an ODE solver).

*Thrust-rate feed-forward* (``ControlOutput.thrust_rate_w``, used by the inner loop for
body-rate feed-forward and to interpolate u across physics substeps): the derivative of
the commanded thrust along the model flow, i.e. the law re-evaluated at the
model-predicted state ``eps`` ahead. The flow is driven by the *measured* thrust
(``R_i e3 sum(rotor thrusts)``) by default, so the rate anticipates how the command will
really move while the attitude loop lags (the measurements that chose it:
``docs/controllers.md``).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from slung_env.arrays import float_array
from slung_env.control import dea_kernels as _k
from slung_env.control.base import ControlOutput
from slung_env.control.dea_config import DEAConfig, DEAGains, load_dea_config, poles_to_coefficients
from slung_env.model.kernels import FormationStatus, formation, tension_scalars
from slung_env.model.params import SystemParams
from slung_env.sim.state import SystemState

__all__ = [
    "DEAConfig",
    "DEAGains",
    "DEADiagnostics",
    "DEALawOutput",
    "DEAController",
    "load_dea_config",
    "poles_to_coefficients",
]


_INPUT_FIELDS = {
    _k.STATUS_NONFINITE_POS: "state.payload_pos_w",
    _k.STATUS_NONFINITE_VEL: "state.payload_vel_w",
    _k.STATUS_NONFINITE_Q: "state.cable_dir",
    _k.STATUS_NONFINITE_W: "state.cable_omega_w",
    _k.STATUS_NONFINITE_REF: "reference.sample(t)",
    _k.STATUS_NONFINITE_EXT: "controller state (mu, dmu, integral error)",
    _k.STATUS_NONFINITE_ROT: "state.uav_rot_w",
    _k.STATUS_NONFINITE_ROTOR: "state.rotor_thrust_n",
}

_SINGULAR_MESSAGES = {
    _k.STATUS_CABLE1_HORIZONTAL: "cable 1 near/below horizontal (q_1z = {m[0]:.3g})",
    _k.STATUS_CABLE2_HORIZONTAL: "cable 2 near/below horizontal (q_2z = {m[1]:.3g})",
    _k.STATUS_COLLINEAR: "cables nearly collinear (|q_1 x q_2| = {m[2]:.3g})",
    _k.STATUS_DECOUPLING: "decoupling matrix ill-conditioned (|det[q_1, q_2, n_1]| = {m[3]:.3g})",
    _k.STATUS_TENSION1: "model tension of cable 1 near zero (T_1 = {m[4]:.3g} N): "
                        "decoupling singular",
    _k.STATUS_FORMATION: "formation reference undefined (reference acceleration near -g e3)",
    _k.STATUS_NONFINITE_RESULT: "non-finite control result",
}


_SL = _k.OUT.slices
_Z0 = _k.OUT.z  # z (18) is followed by the integral errors (3) in the kernel output
_EXT_NEXT = _SL["ext_next"]
_THRUST_RATE = _SL["thrust_rate"]


class DEADiagnostics:
    """Per-cycle record of the DEA controller (world frame), views into one flat array.

    Attributes (read-only properties):
        payload_error_m: (3,) P_ref - P_L (m).
        cable_error: (3,) errors of the cable outputs [q_2x, q_2y, q_1x].
        error_chain: z, (18,): for x, y, z the errors e, e', e'', e''' (m .. m/s^3), then for
            q_2x, q_2y, q_1x the errors e, e'; with integral action (21,), ending with the
            integral errors of x, y, z (m s). ``V_DEA = z^T P z / 2`` with P from
            ``DEAGains.closed_loop_matrix()``.
        integral_error_m_s: (3,) integral of the payload position error (zero without
            integral action).
        mu_n: (2,) extension state mu_i used this cycle (N).
        dmu_n_s: (2,) its rate (N/s).
        nu_n_s2: (2,) virtual inputs ddmu_i (N/s^2).
        u_perp_w: (2, 3) perpendicular thrust components (N).
        thrust_rate_w: (2, 3) d(u_i)/dt (N/s) along the closed-loop model flow (see
            ``DEAConfig.thrust_rate_step_s``); for body-rate feed-forward in the inner loop.
        model_tension_n: (2,) model tensions T_i = mu_i - m_i q_i.(ddP_L + g e3) (N).
        cable_ref: (2, 3) formation reference q_i,ref; cable_ref_rate: (2, 3) its derivative.
        margins: (5,) [q_1z, q_2z, |q_1 x q_2|, |det[q_1, q_2, n_1]|, T_1 (N)] (singularity
            margins; thresholds in ``DEAConfig``).
        status: kernel status code (0 = ok; see ``dea_kernels``).
    """

    __slots__ = ("_out", "status", "_nz")

    def __init__(self, out: np.ndarray, status: int, chain_size: int = 18) -> None:
        self._out = out
        self.status = status
        self._nz = chain_size

    payload_error_m = property(lambda self: self._out[_SL["z"]][0:12:4])
    cable_error = property(lambda self: self._out[_SL["z"]][12:18:2])
    error_chain = property(lambda self: self._out[_Z0:_Z0 + self._nz])
    integral_error_m_s = property(lambda self: self._out[_SL["ie"]])
    mu_n = property(lambda self: self._out[_SL["ext"]][0:2])
    dmu_n_s = property(lambda self: self._out[_SL["ext"]][2:4])
    nu_n_s2 = property(lambda self: self._out[_SL["nu"]])
    u_perp_w = property(lambda self: self._out[_SL["u_perp"]].reshape(2, 3))
    thrust_rate_w = property(lambda self: self._out[_SL["thrust_rate"]].reshape(2, 3))
    model_tension_n = property(lambda self: self._out[_SL["tension"]])
    cable_ref = property(lambda self: self._out[_SL["q_ref"]].reshape(2, 3))
    cable_ref_rate = property(lambda self: self._out[_SL["dq_ref"]].reshape(2, 3))
    margins = property(lambda self: self._out[_SL["margins"]])

    _FIELDS = ("payload_error_m", "cable_error", "error_chain", "integral_error_m_s", "mu_n",
               "dmu_n_s", "nu_n_s2",
               "u_perp_w", "thrust_rate_w", "model_tension_n", "cable_ref", "cable_ref_rate",
               "margins")

    def as_dict(self) -> dict[str, Any]:
        """Copies of all fields (for logging)."""
        d: dict[str, Any] = {name: np.array(getattr(self, name)) for name in self._FIELDS}
        d["status"] = self.status
        return d

    def __repr__(self) -> str:
        return (f"DEADiagnostics(status={self.status}, payload_error_m={self.payload_error_m}, "
                f"cable_error={self.cable_error}, margins={self.margins})")


class DEALawOutput(NamedTuple):
    """Continuous-time law evaluation (``DEAController.continuous_law``).

    Attributes:
        thrust_w: (2, 3) u_i (N); may be non-finite when ok is False.
        nu_n_s2: (2,) virtual inputs = d(dmu_i)/dt (N/s^2).
        ok: False at a singular configuration (see message).
        message: reason when not ok.
        position_error_m: (3,) P_ref - P_L = d/dt of the integral error state (m).
    """

    thrust_w: np.ndarray
    nu_n_s2: np.ndarray
    ok: bool
    message: str
    position_error_m: np.ndarray


def _as_shape(x: Any, shape: tuple[int, ...], field: str) -> np.ndarray:
    """x as a C-contiguous float64 array of ``shape`` (no copy when it already is one)."""
    a = float_array(x)
    if a.shape != shape:
        raise ValueError(f"{field} must have shape {shape}; got {a.shape}")
    return a


def _as3(x: Any, field: str) -> np.ndarray:
    return _as_shape(x, (3,), field)


def _as23(x: Any, field: str) -> np.ndarray:
    return _as_shape(x, (2, 3), field)


def _unit_rows(q: np.ndarray, field: str) -> np.ndarray:
    if not np.all(np.isfinite(q)):
        raise ValueError(f"{field} contains non-finite values")
    n = np.linalg.norm(q, axis=1, keepdims=True)
    if np.any(n <= 1e-9):
        raise ValueError(f"{field} has a zero-length row: {q!r}")
    return q / n


class DEAController:
    """DEA nominal payload-layer controller (no constraint projection).

    Args:
        params: system parameters (masses, cable lengths, g, hover formation, control rate).
        config: gains and singularity thresholds; defaults to ``DEAConfig()``.
        dt_s: period (s) by which the extension states advance per ``compute`` call;
            defaults to ``params.rates.control_dt_s``.
        formation_fn: optional ``f(derivs (5,3), params) -> (3, 2, 3)`` returning
            [q_ref, dq_ref, ddq_ref], e.g. ``slung_env.scenarios.formation_reference``. By
            default the compiled design §5.4 formation is used (same definition, faster).
        warmup: compile / load the numba kernels in the constructor so the first control
            cycle does not pay for it (``warmup_s`` records how long it took).

    ``compute(t, state, reference)`` accepts a reference object with ``sample(t) -> (5, 3)``
    or an already sampled (5, 3) array (position, velocity, acceleration, jerk, snap).
    """

    name = "dea-nominal"

    def __init__(self, params: SystemParams, config: DEAConfig | None = None, *,
                 dt_s: float | None = None,
                 formation_fn: Callable[[np.ndarray, SystemParams], np.ndarray] | None = None,
                 warmup: bool = True) -> None:
        if not isinstance(params, SystemParams):
            raise ValueError(f"params must be a SystemParams; got {type(params).__name__}")
        self.params = params
        self.config = DEAConfig() if config is None else config
        if not isinstance(self.config, DEAConfig):
            raise ValueError(f"config must be a DEAConfig; got {type(config).__name__}")
        self.dt_s = params.rates.control_dt_s if dt_s is None else float(dt_s)
        if not (math.isfinite(self.dt_s) and self.dt_s > 0):
            raise ValueError(f"dt_s must be a finite number > 0; got {dt_s!r}")
        self._formation_fn = formation_fn
        m = params.uav_mass_kg
        length = params.cable_length_m
        self._phys = np.array([m[0], m[1], params.payload.mass_kg, length[0], length[1],
                               params.gravity_m_s2], dtype=float)
        self._lim = self.config.limits_array()
        self._q_hover = np.ascontiguousarray(params.hover_cable_dirs, dtype=float)
        self._hover_u = params.hover_thrusts_w()
        self._no_form = np.zeros((3, 2, 3))
        self._no_rot = np.zeros((2, 3, 3))
        self._no_rotor = np.zeros((2, 4))
        # the pseudo-inverse kernel is compiled only when used (LAPACK pinv is slow to compile)
        self._kernel = (_k.dea_law if self.config.sixth_output == "q1x" else _k.dea_law_pinv)
        self._eps = float(self.config.thrust_rate_step_s)
        self._measured_flow = self.config.thrust_rate_flow == "measured"
        self.set_gains(self.config.gains())
        self._ext = np.zeros(7)
        self._initialised = False
        self._last_u: np.ndarray | None = None
        self.warmup_s = 0.0
        if warmup:
            t0 = time.perf_counter()
            self._warmup()
            self.warmup_s = time.perf_counter() - t0

    # ------------------------------------------------------------------ configuration
    @property
    def gains(self) -> DEAGains:
        return self._gains

    def set_gains(self, gains: DEAGains) -> None:
        """Replace the error-dynamics gains (e.g. from the adaptive tuner); used from next cycle."""
        if not isinstance(gains, DEAGains):
            raise ValueError(f"gains must be a DEAGains; got {type(gains).__name__}")
        self._gains = gains
        self._nz = gains.chain_size
        self._consts = _k.pack_constants(self._phys, self._lim, self._q_hover, gains.payload,
                                         gains.cable)

    # ------------------------------------------------------------------ extension state
    @property
    def extension_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Copies of (mu (2,) N, dmu (2,) N/s)."""
        return self._ext[0:2].copy(), self._ext[2:4].copy()

    @property
    def integral_error(self) -> np.ndarray:
        """Copy of the integral of the payload position error (3,) m s."""
        return self._ext[4:7].copy()

    def set_extension_state(self, mu: Any, dmu: Any, integral_error: Any = None) -> None:
        """Set (mu (2,) N, dmu (2,) N/s) and the integral error (3,) m s (default 0); marks
        the controller initialised."""
        ie = np.zeros(3) if integral_error is None else integral_error
        ext = np.concatenate([np.asarray(mu, dtype=float).reshape(2),
                              np.asarray(dmu, dtype=float).reshape(2),
                              np.asarray(ie, dtype=float).reshape(3)])
        if not np.all(np.isfinite(ext)):
            raise ValueError(f"controller state must be finite; got mu={mu!r}, dmu={dmu!r}, "
                             f"integral_error={integral_error!r}")
        self._ext = ext
        self._initialised = True

    def static_extension_state(self, q: Any, acc: Any | None = None) -> np.ndarray:
        """mu (2,) for which the model payload acceleration equals ``acc`` (default 0) at cable
        directions q (least squares when acc + g e3 is not in span(q_1, q_2))."""
        qa = _unit_rows(_as23(q, "q"), "q")
        aa = np.zeros(3) if acc is None else _as3(acc, "acc")
        return _k.static_extension(qa, np.zeros((2, 3)), aa, self._phys)

    def reset(self, state: SystemState | None = None) -> None:
        """Clear the extension states and the last command; initialise the extension from
        ``state`` if given, else at the first ``compute`` (per ``config.extension_init``)."""
        self._last_u = None
        self._initialised = False
        self._ext = np.zeros(7)
        if state is not None:
            self._init_from_state(state)

    def _init_from_state(self, state: SystemState) -> None:
        q = _unit_rows(_as23(state.cable_dir, "state.cable_dir"), "state.cable_dir")
        w = _as23(state.cable_omega_w, "state.cable_omega_w")
        if not np.all(np.isfinite(w)):
            raise ValueError("state.cable_omega_w contains non-finite values")
        if self.config.extension_init == "thrust":
            rot = np.asarray(state.uav_rot_w, dtype=float)
            thrust = np.asarray(state.rotor_thrust_n, dtype=float).sum(axis=1)
            if not np.all(np.isfinite(rot)):
                raise ValueError("state.uav_rot_w contains non-finite values")
            if not np.all(np.isfinite(thrust)):
                raise ValueError("state.rotor_thrust_n contains non-finite values")
            u = np.ascontiguousarray(rot[:, :, 2] * thrust[:, None])
            wt = w - np.sum(w * q, axis=1, keepdims=True) * q
            mu = tension_scalars(q, wt, u, self._phys[0:2], self._phys[3:5])
        else:
            mu = self.static_extension_state(q)
        self.set_extension_state(mu, np.zeros(2))

    # ------------------------------------------------------------------ the control law
    @staticmethod
    def _as_ref(ref: Any) -> np.ndarray:
        ref = float_array(ref)
        if ref.shape != (5, 3):
            raise ValueError(f"reference.sample(t) must have shape (5, 3); got {ref.shape}")
        return ref

    def _sample(self, t: float, reference: Any, eps: float) -> tuple[np.ndarray, np.ndarray]:
        """The reference at t and at t + eps (Taylor step, zero 5th derivative, for an array)."""
        if type(reference) is np.ndarray:
            ref = self._as_ref(reference)
            if eps <= 0.0:
                return ref, ref
            ref_eps = ref.copy()
            ref_eps[:4] += eps * ref[1:]
            return ref, ref_eps
        ref = self._as_ref(reference.sample(t))
        return ref, (self._as_ref(reference.sample(t + eps)) if eps > 0.0 else ref)

    def _form(self, ref: np.ndarray) -> np.ndarray:
        if not np.all(np.isfinite(ref)):
            raise ValueError("reference.sample(t) contains non-finite values")
        form = np.ascontiguousarray(self._formation_fn(ref, self.params), dtype=np.float64)
        if form.shape != (3, 2, 3):
            raise ValueError(f"formation_fn must return shape (3, 2, 3); got {form.shape}")
        return form

    def _call(self, pos, vel, q, w, ext, ref, ref_eps, eps, dt, rot=None, rotor=None):
        if rot is None:
            rot, rotor, measured = self._no_rot, self._no_rotor, False
        else:
            measured = True
        if self._formation_fn is None:
            return self._kernel(pos, vel, q, w, ext, ref, ref_eps, self._no_form, self._no_form,
                                False, self._consts, eps, dt, rot, rotor, measured)
        return self._kernel(pos, vel, q, w, ext, ref, ref_eps, self._form(ref),
                            self._form(ref_eps) if eps > 0.0 else self._no_form, True,
                            self._consts, eps, dt, rot, rotor, measured)

    @staticmethod
    def _raise_input(status: int) -> None:
        if status == _k.STATUS_ZERO_Q:
            raise ValueError("state.cable_dir has a zero-length row")
        raise ValueError(f"{_INPUT_FIELDS[status]} contains non-finite values")

    def compute(self, t: float, state: SystemState, reference: Any) -> ControlOutput:
        """One control cycle.

        Args:
            t: time (s) at which the reference is sampled.
            state: measured state (uses payload_pos_w, payload_vel_w, cable_dir, cable_omega_w).
            reference: object with ``sample(t) -> (5, 3)`` or a (5, 3) array.

        Returns:
            ControlOutput with thrust_w (2, 3) N (the same array as nominal_thrust_w), a
            ``DEADiagnostics`` and thrust_rate_w (2, 3) N/s (see ``DEADiagnostics``). At a
            singular configuration ok is False, the thrust is the last good command (hover
            thrusts before the first one), its rate zero, and the extension state is held.

        Raises:
            ValueError: a state field or the reference is non-finite or mis-shaped.
        """
        pos = _as3(state.payload_pos_w, "state.payload_pos_w")
        vel = _as3(state.payload_vel_w, "state.payload_vel_w")
        q = _as23(state.cable_dir, "state.cable_dir")
        w = _as23(state.cable_omega_w, "state.cable_omega_w")
        ref, ref_eps = self._sample(t, reference, self._eps)
        if not self._initialised:
            self._init_from_state(state)
        rot = rotor = None
        if self._measured_flow and state.uav_rot_w is not None \
                and state.rotor_thrust_n is not None:
            rot = _as_shape(state.uav_rot_w, (2, 3, 3), "state.uav_rot_w")
            rotor = _as_shape(state.rotor_thrust_n, (2, 4), "state.rotor_thrust_n")
        status, out = self._call(pos, vel, q, w, self._ext, ref, ref_eps, self._eps, self.dt_s,
                                 rot, rotor)
        if status == _k.STATUS_OK:
            u = out[0:6].reshape(2, 3)
            self._ext = out[_EXT_NEXT]
            self._last_u = u
            return ControlOutput(u, u, True, "", DEADiagnostics(out, status, self._nz),
                                 out[_THRUST_RATE].reshape(2, 3))
        if status < 20:
            self._raise_input(status)
        u = (self._last_u if self._last_u is not None else self._hover_u).copy()
        message = "DEA: " + _SINGULAR_MESSAGES[status].format(m=out[_SL["margins"]])
        return ControlOutput(u, u, False, message, DEADiagnostics(out, status, self._nz),
                             np.zeros((2, 3)))

    def continuous_law(self, t: float, pos: Any, vel: Any, q: Any, w: Any, mu: Any, dmu: Any,
                       reference: Any, integral_error: Any = None) -> DEALawOutput:
        """The same law in continuous time, for integrating (x, mu, dmu) with an ODE solver.

        The closed loop is ``x' = model(x, u)``, ``mu' = dmu``, ``dmu' = nu`` (and, with integral
        action, ``integral_error' = position_error_m``) with ``(u, nu, ...) =
        continuous_law(t, x, mu, dmu, reference, integral_error)``. Leaves the controller's
        state alone.

        Raises:
            ValueError: non-finite or mis-shaped inputs.
        """
        ie = np.zeros(3) if integral_error is None else integral_error
        ext = np.concatenate([np.asarray(mu, dtype=float).reshape(2),
                              np.asarray(dmu, dtype=float).reshape(2),
                              np.asarray(ie, dtype=float).reshape(3)])
        ref, _ = self._sample(t, reference, 0.0)
        status, out = self._call(_as3(pos, "pos"), _as3(vel, "vel"), _as23(q, "q"),
                                 _as23(w, "w"), ext, ref, ref, 0.0, 0.0)
        if 0 < status < 20:
            self._raise_input(status)
        ok = status == _k.STATUS_OK
        message = "" if ok else _SINGULAR_MESSAGES[status].format(m=out[_SL["margins"]])
        return DEALawOutput(out[0:6].reshape(2, 3), out[_SL["nu"]], ok, message,
                            out[_SL["z"]][0:12:4])

    # ------------------------------------------------------------------ model access (tests, QP)
    def decoupling(self, q: Any, w: Any, mu: Any, dmu: Any
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(A (6,6), b (6,), tangent basis (2,2,3)) of
        ``[d4P_L; ddq_2x; ddq_2y; ddq_1x] = A [nu_1, nu_2, a_1, b_1, a_2, b_2] + b``
        with ``u_perp_i = a_i t1_i + b_i t2_i``."""
        return _k.decoupling_system(_unit_rows(_as23(q, "q"), "q"), _as23(w, "w"),
                                    np.asarray(mu, dtype=float).reshape(2),
                                    np.asarray(dmu, dtype=float).reshape(2), self._phys)

    def lie_derivatives(self, q: Any, w: Any, mu: Any, dmu: Any, nu: Any, u_perp: Any
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Exact (ddP_L, d3P_L, d4P_L (3,) each, ddq (2,3)) along the extended state for the
        inputs (nu (2,), u_perp (2,3)). q must be unit and w tangent (w_i . q_i = 0)."""
        return _k.lie_derivatives(_as23(q, "q"), _as23(w, "w"),
                                  np.asarray(mu, dtype=float).reshape(2),
                                  np.asarray(dmu, dtype=float).reshape(2),
                                  np.asarray(nu, dtype=float).reshape(2),
                                  _as23(u_perp, "u_perp"), self._phys)

    def formation(self, reference_derivs: Any) -> np.ndarray:
        """(3, 2, 3) [q_ref, dq_ref, ddq_ref] of the formation used for a (5, 3) reference."""
        ref = self._as_ref(reference_derivs)
        if self._formation_fn is not None:
            return np.asarray(self._formation_fn(ref, self.params), dtype=float)
        status, q_ref, dq_ref, ddq_ref = formation(ref[2], ref[3], ref[4], self._q_hover,
                                                   self._phys[5], self._lim[4])
        if status != FormationStatus.OK:
            raise ValueError("formation undefined: |a_ref + g e3| too small or a_ref near -2g e3")
        return np.stack([q_ref, dq_ref, ddq_ref])

    # ------------------------------------------------------------------ internals
    def _warmup(self) -> None:
        q = self._q_hover.copy()
        w = np.zeros((2, 3))
        mu = _k.static_extension(q, w, np.zeros(3), self._phys)
        ext = np.concatenate([mu, np.zeros(5)])
        ref = np.zeros((5, 3))
        self._kernel(np.zeros(3), np.zeros(3), q, w, ext, ref, ref, self._no_form, self._no_form,
                     False, self._consts, self._eps, self.dt_s, self._no_rot, self._no_rotor, True)
        _k.lie_derivatives(q, w, mu, np.zeros(2), np.zeros(2), w, self._phys)
