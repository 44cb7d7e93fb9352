"""The emission view: the source page's linear matrix in the feature states.

Its rank is read at the layout's numbers; its generic rank exactly, modulo
primes (:mod:`observa.analysis.rank`).  It is the only view in which the
placement condition of a sensor type is derived exactly.
"""

from __future__ import annotations

import random

from observa.analysis.linalg import rank_mod_p, structure
from observa.analysis.views.base import View
from observa.errors import InputError
from observa.model.emission import build_emission
from observa.seeds import SEED
from observa.model.kinematics import quaternion_rotation_unnormalized
from observa.sensors import REGISTRY
from observa.vocabulary import CONDITION_SECONDS


class EmissionView(View):
    name = "emission"
    summary = "the linear model of the Palouse RoboSub page: readings are linear in feature states"
    assumption = "R's nine entries and the rate products are free numbers, not tied together"
    physical = False

    def states(self, layout, centripetal=None) -> tuple:
        return build_emission(layout, self.centripetal(layout, centripetal)).states

    def analyze(self, layout, *, centripetal=None, at=None, x=None, seed=0,
                condition_seconds=CONDITION_SECONDS, ambiguities=False, compare=True, sigma=False):  # fmt: skip
        from dataclasses import replace

        from observa.analysis.bounds import snapshot_bound
        from observa.analysis.rank import emission_structure, rank_report

        if at or ambiguities or x is not None:
            raise InputError("an operating point and the ambiguity search apply to the local and dynamic views")
        model, H, st = emission_structure(layout, self.centripetal(layout, centripetal))
        report = rank_report(layout, model, st, condition_seconds)
        if sigma:
            b = snapshot_bound(H, model.noise, report.states, report.observable, report.combinations, report.rank)
            report = replace(report, sigma=b.sigma, combination_sigma=b.combination_sigma)
        return report, st

    def generic_rank(self, layout, centripetal=None) -> int:
        from observa.analysis.rank import generic_rank

        return generic_rank(build_emission(layout, self.centripetal(layout, centripetal))).rank

    def general_structure(self, layout, centripetal=None):
        model = build_emission(layout, self.centripetal(layout, centripetal))
        return model.states, structure(model.random_numeric())

    def placement_condition(self, layout, centripetal, target: int) -> str:
        from observa.analysis.rank import PRIMES

        model = build_emission(layout, self.centripetal(layout, centripetal))
        prime = PRIMES[0]
        kind = REGISTRY[layout.sensors[0].type]

        def rank_on(position_of=None, rotation_of=None) -> int:
            rng = random.Random(SEED + 1)
            return rank_mod_p(model.modular(prime, rng, position_of, rotation_of), prime)

        rng = random.Random(SEED + 2)
        draw = lambda: [rng.randrange(1, prime) for _ in range(3)]  # noqa: E731
        a, u, v = draw(), draw(), draw()
        if kind.position_required and len(layout.sensors) >= 2:
            on_point = lambda s: a  # noqa: E731

            def on_line(s):
                t = rng.randrange(1, prime)
                return [(a[k] + t * u[k]) % prime for k in range(3)]

            def on_plane(s):
                t, w = rng.randrange(1, prime), rng.randrange(1, prime)
                return [(a[k] + t * u[k] + w * v[k]) % prime for k in range(3)]

            if rank_on(on_plane) < target:
                return "non-coplanar positions"
            if rank_on(on_line) < target:
                return "non-collinear positions"
            if rank_on(on_point) < target:
                return "distinct positions"
        if kind.selectable_axes and len(layout.sensors) >= 2:
            shared = [x % prime for row in quaternion_rotation_unnormalized(draw() + [1]) for x in row]
            if rank_on(rotation_of=lambda s: shared) < target:
                return "distinct mounting directions"
        return "none: any placement reaches it"
