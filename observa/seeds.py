"""The seed of every random draw observa makes: results are deterministic.

One constant in a module of its own, so that the layout (the seeded value a
position symbol takes), the model and the analyses share it without the
layout depending on the model.
"""

#: Seed of every random draw observa makes; results are deterministic.
SEED = 20170125
