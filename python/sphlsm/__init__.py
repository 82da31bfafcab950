"""SPH-LSM helpers: LAMMPS input for lattice bodies (more scene tools follow)."""

__version__ = "0.1.0"
