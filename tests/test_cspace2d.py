"""The paper's 2-D C-space study, made fair: the obstacle is seen wherever it is, the static
C-force follows the present q, and the claims are counted over a sweep."""

import numpy as np
import pytest

from agents.paper.cspace2d import SIZES_RAD, VARIANTS, Ellipse, Setup, claims, crossing, simulate


@pytest.mark.parametrize("size", sorted(SIZES_RAD))
def test_a_static_ellipse_is_avoided_by_every_variant_with_no_force_beyond_the_influence_radius(size):
    ob = Ellipse((0.0, 0.05), (0.0, 0.0), SIZES_RAD[size])
    setup = Setup()
    cells = ob.cells(0.0, setup.cell_rad)
    rho = setup.cforce.influence_radius_rad
    for variant in VARIANTS[1:]:
        r = simulate(variant, ob, setup)
        assert not r.collided, (size, variant)
        assert r.reached or variant == "cog", (size, variant)  # COG crawls past the large one (README)
        # at each step the force acts at the q before the step
        nearest = np.min(np.linalg.norm(r.path_rad[:-1, None] - cells[None], axis=2), axis=1)
        far = nearest > rho + 1e-9
        if variant != "cog":  # COG's term is relative to the arm's own motion, also beyond rho
            assert np.all(r.force[far] == 0.0), (size, variant)
        assert np.any(r.force[~far] != 0.0)
    assert simulate("none", ob, setup).collided


def test_the_obstacle_is_seen_off_any_fixed_grid():
    far = Ellipse((5.0, -4.0), (0.0, 0.0), (0.3, 0.2))
    cells = far.cells(0.0, 0.05)
    assert len(cells) > 50 and np.all(far.level(cells, 0.0) <= 1.0)


def test_a_crossing_ellipse_hits_the_static_c_force_and_md_pd_avoid_it():
    ob = crossing(1.0, 3.0, SIZES_RAD["medium"])
    assert simulate("static", ob).collided
    for v in ("md", "pd"):
        r = simulate(v, ob)
        assert r.reached and not r.collided, v


def test_claims_count_only_cases_where_both_md_and_pd_avoid_and_reach():
    def row(v, speed, collided, t, acc):
        return {
            "obstacle": "moving",
            "speed_rad_per_s": speed,
            "crossing_time_s": 2.0,
            "size": "small",
            "variant": v,
            "collided": collided,
            "reached": True,
            "time_to_target_s": t,
            "squared_acceleration": acc,
        }

    rows = [
        row("md", 1.0, False, 9.0, 1.0),
        row("pd", 1.0, False, 8.0, 2.0),  # both claims hold
        row("md", 2.0, False, 8.0, 3.0),
        row("pd", 2.0, False, 9.0, 1.0),  # neither holds
        row("md", 3.0, True, 8.0, 3.0),
        row("pd", 3.0, False, 7.0, 1.0),
    ]  # not compared
    found = claims(rows)
    assert found["PD reaches the target sooner than MD"] == (1, 0, 2)
    assert found["MD moves more smoothly than PD"] == (1, 0, 2)
    tie = [row("md", 1.0, False, 9.0, 1.0), row("pd", 1.0, False, 9.005, 1.01)]
    assert claims(tie)["PD reaches the target sooner than MD"] == (0, 1, 1)
    assert claims(tie)["MD moves more smoothly than PD"] == (0, 1, 1)
