"""Aerodynamics from geometry: stability derivatives of a configuration estimated by the USAF Stability and Control
DATCOM methods (docs/estimation.md). The planform and body quantities the methods use (``planform``), the methods
themselves, one function each (``methods``, with the vortex lattice of ``vortex`` and ``tail_lattice``), the
namelists of one case read into them (``reader``), and the build-up of a case into its derivatives (``estimate``,
by its steps ``estimate_layout``, ``estimate_longitudinal``, ``estimate_lateral``, ``estimate_drag``; ``body_tail``
without a wing; ``buildup``, what both share). Pure Python and numpy, like ``app.dynamics``: no database, no web; a DATCOM
input deck is read into namelists by ``app.configurations.deck``, which the outer packages call."""

from app.aerodynamics.estimate import LINEAR_ALPHA_DEG, MAX_MACH, UNMODELLED, estimate
from app.aerodynamics.reader import DIM_METRES, Namelists, Refused
from app.aerodynamics.result import Estimate

__all__ = [
    "DIM_METRES",
    "LINEAR_ALPHA_DEG",
    "MAX_MACH",
    "UNMODELLED",
    "Estimate",
    "Namelists",
    "Refused",
    "estimate",
]
