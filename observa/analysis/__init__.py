"""Analyses: verdicts, views, rank, dependencies, minimum counts, degeneracy
and ambiguities.  They take layouts and models and return report objects."""
