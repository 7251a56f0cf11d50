"""seatmj: semi-active MR seat suspensions of rotorcraft crew seats, in MuJoCo."""

__version__ = "0.1.0"
