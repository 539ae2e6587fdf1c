"""Pure numerical core: linear flight-dynamics models, modes, criteria (numpy/scipy/stdlib only).

Nothing here imports FastAPI, SQLAlchemy or pydantic; inputs and outputs are frozen dataclasses in SI
units. The service layer (`app.analysis`) converts requests and stored data into these types.
"""

from app.dynamics.inputs import (
    Aerodynamics,
    DimensionalDerivatives,
    FlightCondition,
    MassProperties,
    ModelError,
    ReferenceGeometry,
    ReferenceMotion,
)
from app.dynamics.model import LinearModel, build_model, build_model_dimensional
from app.dynamics.modes import ModalAnalysis, Mode, analyse

__all__ = [
    "Aerodynamics",
    "DimensionalDerivatives",
    "FlightCondition",
    "LinearModel",
    "MassProperties",
    "ModalAnalysis",
    "Mode",
    "ModelError",
    "ReferenceGeometry",
    "ReferenceMotion",
    "analyse",
    "build_model",
    "build_model_dimensional",
]
