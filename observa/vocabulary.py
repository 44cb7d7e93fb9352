"""The names the layout file, the command line and the analyses share,
written once.  Light on purpose: the command line reads it for every
``--help`` without importing numpy.  Each tuple is checked against what it
names (the view registry, the simulator's motions) when those load.
"""

VIEWS = ("emission", "local", "dynamic")
CENTRIPETAL_MODELS = ("full", "diagonal")
MOTIONS = ("excite", "still", "cruise", "tumble", "flip")
FRAMES = ("FLU", "FRD")

#: Seconds the exact degeneracy condition may take by default: a bundled
#: degenerate layout needs 0.3-0.7 s, so a busy machine still finds it.
CONDITION_SECONDS = 3.0

#: observa check: a σ worse than the baseline's by more than this fraction is a regression.
CHECK_TOLERANCE = 0.10
