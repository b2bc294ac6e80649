"""ikgen: a symbolic inverse-kinematics compiler for serial robot arms."""

__version__ = "0.1.0"
