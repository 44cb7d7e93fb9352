"""observa: what a sensor layout can and cannot know, before you build it.

The import package and the command are ``observa``; the distribution on an
index is ``observa-sensors`` (the name ``observa`` belongs to an unrelated
project).
"""

__version__ = "0.1.0"
