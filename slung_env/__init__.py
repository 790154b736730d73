"""slung-env: two quadrotors carrying one cable-suspended payload, in MuJoCo."""

__version__ = "0.1.0"
