"""Models: symbols, rigid-body kinematics, the emission matrix, the physical
measurement and motion model, and the compiled kernels."""
