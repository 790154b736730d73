"""MuJoCo simulator with the inner attitude loop, typed state and disturbances."""

from slung_env.sim.disturbances import DisturbanceConfig, NoiseConfig, WindConfig, mismatched
from slung_env.sim.simulator import Simulator, SimulatorError
from slung_env.sim.state import SystemState

__all__ = ["DisturbanceConfig", "NoiseConfig", "WindConfig", "mismatched", "Simulator",
           "SimulatorError", "SystemState"]
