"""Env wrappers: the safety projection for both the Gymnasium and the PettingZoo API."""

from slung_env.wrappers.safety import ParallelSafetyProjection, ProjectionHook, SafetyProjection

__all__ = ["ParallelSafetyProjection", "ProjectionHook", "SafetyProjection"]
