"""Pure-numpy reference implementations (twins) of the numba kernels."""
