"""Placing ``n`` sensors of one kind: the candidates (points of
``[mounting]`` × mounting directions × option sets), their rows, the
greedy choice with swaps, every set when few enough, the convex
relaxation's bound, and the continuous refinement inside a box."""

from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np

from observa.analysis.placement.candidates import DIRECTIONS, MAX_CANDIDATES, article, grid, rotation_for
from observa.analysis.placement.common import NEW_NAME, Added, PlacementInputError, operating_points
from observa.analysis.placement.criteria import Problem
from observa.analysis.placement.feasibility import option_sets, single_ray
from observa.analysis.placement.removal import Setting
from observa.analysis.placement.rows import candidate_rows
from observa.analysis.placement.search import choose, exhaustive, greedy, refine, swaps
from observa.analysis.jets import input_names
from observa.errors import InputError
from observa.sensors import REGISTRY

#: With at most this many sets of candidates, every set is tried: the answer
#: is the best of them and no bound is needed.
EXACT_SETS = 5000
#: Bytes the candidates' information matrices may take.
MEMORY = 4e8


@dataclass(frozen=True)
class Placement:
    """What :func:`place` chose, and how far it looked."""

    added: tuple
    criterion_before: float
    criterion_after: float
    bound_gap: float | None
    points: np.ndarray
    directions: int
    candidate_count: int
    affine: bool
    refined: float | None
    bound_method: str | None



def directions_for(kind: str, opts: dict, frame: str) -> list:
    """Mounting rotations tried: a partial-axis part's first axis along each
    of :data:`DIRECTIONS`; a single-ray part (a rangefinder) looking down
    first, then along each of them and their opposites (a ray is not its
    opposite) that look downwards; none for a part whose axes do not turn or read every axis."""
    k = REGISTRY[kind]
    if not k.mounted:
        return [(0.0, 0.0, 0.0)]
    axes = opts.get("axes")
    if k.selectable_axes and axes is not None and len(axes) < len(k.rows):
        return [rotation_for(d) for d in DIRECTIONS]
    if single_ray(kind, opts):
        down = np.array([0.0, 0.0, -1.0 if frame == "FLU" else 1.0])
        # only rays that meet the floor with the body level (the views also read it level)
        rays = [down] + [s * d for d in DIRECTIONS for s in (1, -1) if s * d @ down > 0.1 and not np.allclose(s * d, down)]
        return [rotation_for(d) for d in rays]
    return [(0.0, 0.0, 0.0)]


def candidates_of(layout, at: Setting, kind, n, options, step) -> tuple:
    """``(points, option sets, invented keys, directions)`` of a placement,
    the count of candidates checked against the limits."""
    k = REGISTRY[kind]
    if k.position_required:
        m = layout.mounting
        if m is None:
            raise InputError(f"{layout.source}: [mounting]: placing {article(kind)} needs a box or points to put it "
                             "at, e.g. [mounting] box = { min = [-0.5, -0.3, -0.2], max = [0.5, 0.3, 0.2] }")
        try:
            points = grid(m.box, step) if m.box is not None else np.array(m.points, float)
        except InputError as exc:
            raise PlacementInputError(str(exc), "step") from None
    else:
        points = np.zeros((1, 3))
    # each added sensor its own invented options (a range sensor its own beacon), as in feasibility
    sets = option_sets(kind, n, options, at.seed)
    invented = tuple(key for key in sets[0] if key not in (options or {}))
    if not invented:
        sets = sets[:1]
    directions = directions_for(kind, sets[0], layout.frame)
    total = len(points) * len(directions) * len(sets)
    if total > MAX_CANDIDATES:
        raise PlacementInputError(f"{len(points):,} points × {len(directions)} directions"
                                  + (f" × {len(sets)} option sets" if len(sets) > 1 else "")
                                  + f" = {total:,} candidates; at most {MAX_CANDIDATES:,}: take a coarser grid "
                                  "step or fewer points", "step")  # fmt: skip
    columns = len(at.view.states(layout)) + (len(input_names()) if at.how == "window" else 0)
    if total * columns**2 * 8 > MEMORY:
        raise PlacementInputError(f"{total:,} candidates over {columns} columns (the input jets "
                                  f"included) need {total * columns**2 * 8 / 1e9:.1f} GB; at most "
                                  f"{MEMORY / 1e9:g} GB: take a coarser grid step or fewer points", "step")  # fmt: skip
    return points, sets, invented, directions


def place(layout, at: Setting, kind, n, options, step, tell) -> Placement:
    k = REGISTRY[kind]
    rng = np.random.default_rng([at.seed, 7])
    points, sets, invented, directions = candidates_of(layout, at, kind, n, options, step)
    total = len(points) * len(directions) * len(sets)
    tell(f"the rows of {total:,} candidates", 0.6)
    pts = operating_points(layout, at.view, at.seed, at.duration, at.motion, at.rate)
    positions = np.repeat(points, len(directions), axis=0)
    rotations = tuple(directions[i % len(directions)] for i in range(len(positions)))
    parts, slot_of = [], []
    for j, opts in enumerate(sets):
        states, base, c = candidate_rows(layout, kind, opts, positions, rotations, at.how, pts, rng)
        parts.append(c)
        slot_of += [j] * len(c)
    rows = np.concatenate([c.rows for c in parts]) if len(parts) > 1 else parts[0].rows
    finite = np.isfinite(rows).all(axis=(1, 2))
    keep = np.flatnonzero(finite)
    all_pos = np.concatenate([c.positions for c in parts])[keep]
    all_rot = tuple(r for c in parts for r in c.rotations)
    all_rot = tuple(all_rot[i] for i in keep)
    slot_of = [slot_of[i] for i in keep]
    affine = parts[0].affine and len(parts) == 1
    problem = Problem.build(states, at.targets, base, rows[keep], at.criterion)
    repeat = not k.position_required
    tell("greedy choice and swaps", 0.7)
    n_pick = n if repeat else min(n, len(keep))
    chosen, relaxed = choose(problem, n_pick, repeat) if n_pick else ([], None)
    if at.criterion != "d" and n_pick:
        # while a target is still unseen every variance is the prior's, so the
        # a and e greedy steps cannot tell candidates apart: swaps also start
        # from the d choice, and the better end is kept
        from dataclasses import replace

        other = swaps(problem, greedy(replace(problem, criterion="d"), n_pick, repeat), repeat)
        if problem.of(other) > problem.of(chosen):
            chosen = other
    exact = not repeat and n_pick and comb(len(keep), n_pick) <= EXACT_SETS
    if exact:
        tell(f"every one of {comb(len(keep), n_pick):,} sets", 0.75)
        best, best_value = exhaustive(problem, n_pick)
        if best_value > problem.of(chosen):
            chosen = list(best)
    value = picked = problem.of(chosen)
    chosen_pos = all_pos[chosen] if len(chosen) else np.zeros((0, 3))
    refined = False
    if affine and layout.mounting is not None and layout.mounting.box is not None and len(chosen):
        keep_cols = [states.index(s) for s in problem.states]
        rows_at = lambda p, r: parts[0].rows_at(p, r)[:, keep_cols] / problem.scale
        rots = [all_rot[i] for i in chosen]
        tell("refinement inside the box", 0.8)
        new_pos, new_value = _refine(problem, chosen_pos, rots, rows_at, layout.mounting.box)
        if new_value > value and not _crowded(new_pos, chosen_pos):
            chosen_pos, value, refined = new_pos, new_value, True
    gap = method = None
    if repeat and len(keep) == 1:
        pass  # one candidate, taken n times: nothing was chosen, no gap to state
    elif exact:
        method = "exhaustive"
        gap = 1.0 if at.criterion == "d" else None
    elif at.criterion == "d" and len(chosen):
        # the relaxation bounds sets of these candidates: the gap is the
        # candidates' choice against it, before the refinement moves them
        method = "relaxation"  # (choose solved it, and rounded it into a start for the swaps)
        gap = float(np.exp(min(0.0, picked - relaxed.bound) / len(at.targets))) if np.isfinite(picked) else 0.0
    taken = {s.name for s in layout.sensors}
    added, j = [], 1
    for i, p in zip(chosen, chosen_pos):
        while NEW_NAME.format(kind=kind, k=j) in taken:
            j += 1
        name = NEW_NAME.format(kind=kind, k=j)
        taken.add(name)
        pos = tuple(float(np.round(v, 6)) for v in p) if k.position_required else (0.0, 0.0, 0.0)
        added.append(Added(kind, name, pos, tuple(all_rot[i]), dict(sets[slot_of[i]]), invented))
    gain = value - picked if refined else None
    return Placement(tuple(added), problem.of([]), value, gap, points, len(directions), len(keep), affine,
                     gain, method)  # fmt: skip


#: Two parts cannot share a point: the refinement may not bring two chosen
#: sensors closer than this (metres) unless their candidates already were.
MIN_SPACING = 0.01


def _crowded(refined: np.ndarray, chosen: np.ndarray) -> bool:
    """The refinement moved two sensors onto (nearly) one point: the
    criterion would count both, no hull holds both."""
    for i in range(len(refined)):
        for j in range(i):
            if (np.linalg.norm(refined[i] - refined[j]) < MIN_SPACING
                    and np.linalg.norm(chosen[i] - chosen[j]) >= MIN_SPACING):  # fmt: skip
                return True
    return False


def _refine(problem, positions, rotations, rows_at, box):
    """The continuous refinement, each sensor's mounting rotation held."""

    def information(P):
        F = problem.base.copy()
        for p, r in zip(P, rotations):
            G = rows_at(p, r)
            F += G.T @ G
        return F

    return refine(problem, positions, information, box)
