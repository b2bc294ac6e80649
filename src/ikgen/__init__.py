"""ikgen: a symbolic inverse-kinematics compiler for serial robot arms."""

__version__ = "0.1.0"
from .native import load  # noqa: E402,F401  (ikgen.load: compile and load a generated C solver)
