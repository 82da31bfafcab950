"""The lattice input builders live in the user-facing package python/sphlsm."""

from sphlsm.lattice import block, connection_counts, perturb  # noqa: F401
