"""Behaviour of the C-force and stiffness laws (pure numpy; no simulator)."""

import numpy as np
import pytest

from softarm_env.config import CForceConfig, StiffnessConfig, replace
from softarm_env.control import PRESETS, CForce, static_cforce, stiffness_fraction
from softarm_env.control.cforce import cluster_centres

P = CForceConfig()
DV = 0.0873**3
Q = np.array([0.0, 0.5, 0.0])


def law(variant):
    return CForce(replace(P, variant=variant), 0.01, DV)


def blob(centre, n=5, spread=0.03, seed=0):
    return np.asarray(centre) + np.random.default_rng(seed).uniform(-spread, spread, size=(n, 3))


def test_no_cforce_beyond_influence_radius():
    far = Q + np.array([P.influence_radius_rad + 0.01, 0.0, 0.0])
    np.testing.assert_array_equal(static_cforce(Q, far[None], P, DV), np.zeros(3))
    for variant in ("static", "md", "pd", "cog"):
        c = law(variant)
        c(Q, np.zeros(3), far[None])
        np.testing.assert_array_equal(c(Q, np.zeros(3), (far + 0.001)[None]), np.zeros(3))
    np.testing.assert_array_equal(law("none")(Q, np.zeros(3), blob(Q + 0.05)), np.zeros(3))


def test_cforce_pushes_away_and_grows_when_closer():
    f = static_cforce(Q, (Q + np.array([0.1, 0.0, 0.0]))[None], P, DV)
    assert f[0] < 0 and abs(f[1]) < 1e-12 and abs(f[2]) < 1e-12
    closer = static_cforce(Q, (Q + np.array([0.05, 0, 0]))[None], P, DV)
    assert np.linalg.norm(closer) > np.linalg.norm(f)
    # resolution independence: twice the cells at an eighth of the volume... same integral
    fine = static_cforce(Q, blob(Q + np.array([0.1, 0, 0]), n=400, seed=3), P, DV / 8)
    coarse = static_cforce(Q, blob(Q + np.array([0.1, 0, 0]), n=50, seed=3), P, DV)
    assert fine[0] == pytest.approx(coarse[0], rel=0.25)


@pytest.mark.parametrize("variant", ["md", "pd", "cog"])
def test_velocity_terms_only_for_a_moving_obstacle(variant):
    cells = blob(Q + np.array([0.15, 0.0, 0.0]))
    still_law, moving_law = law(variant), law(variant)
    still_law(Q, np.zeros(3), cells)
    moving_law(Q, np.zeros(3), cells)
    still = still_law(Q, np.zeros(3), cells)
    np.testing.assert_allclose(still, static_cforce(Q, cells, P, DV), atol=1e-12)
    approaching = cells - np.array([0.02, 0.0, 0.0])  # moved towards q
    extra = moving_law(Q, np.zeros(3), approaching) - static_cforce(Q, approaching, P, DV)
    assert extra[0] < 0  # the added term pushes away from the approaching obstacle
    receding = law(variant)
    receding(Q, np.zeros(3), cells)
    away = cells + np.array([0.02, 0.0, 0.0])
    assert (receding(Q, np.zeros(3), away) - static_cforce(Q, away, P, DV))[0] > 0


def test_clusters():
    cells = np.vstack([blob([0, 0, 0], seed=1), blob([1, 1, 1], seed=2)])
    centres = cluster_centres(cells, 0.2)
    assert len(centres) == 2
    np.testing.assert_allclose(sorted(centres[:, 0]), [cells[:5, 0].mean(), cells[5:, 0].mean()])


def test_v_vst_softens_with_speed_and_is_stiff_when_clamped():
    p = PRESETS["v_vst"]
    slow = stiffness_fraction(p, np.array([0.1, 0.1, 0.1]), np.zeros(3))
    fast = stiffness_fraction(p, np.array([1.2, 1.3, 1.4]), np.zeros(3))
    assert np.all(fast < slow) and np.all(slow == p.max_fraction)
    clamped = stiffness_fraction(p, np.zeros(3), np.array([5.0, 5.0, 5.0]))
    np.testing.assert_array_equal(clamped, p.max_fraction)  # the flaw the paper points out


def test_cf_vst_full_when_nothing_near_and_softer_with_force():
    for name, low in (("cf_vsta", 0.68), ("cf_vstb", 0.30)):
        p = PRESETS[name]
        np.testing.assert_array_equal(stiffness_fraction(p, np.ones(3), np.zeros(3)), 1.0)
        fracs = [stiffness_fraction(p, np.zeros(3), np.full(3, f))[0] for f in (0.6, 0.65, 0.7, 100.0)]
        assert fracs[0] > fracs[1] > fracs[2] > fracs[3] == low


def test_every_reference_stays_in_range():
    rng = np.random.default_rng(0)
    for policy in ("max", "min", "v_vst", "cf_vst", "combined"):
        p = StiffnessConfig(policy=policy, min_fraction=0.3, max_fraction=0.9)
        for _ in range(200):
            s = stiffness_fraction(p, rng.normal(0, 3, 3), rng.normal(0, 3, 3))
            assert np.all((s >= 0.3) & (s <= 0.9))


def test_combined_law_uses_vision_weight():
    p = StiffnessConfig(policy="combined", min_fraction=0.3)
    qdot = np.full(3, 0.8)
    assert np.all(stiffness_fraction(p, qdot, np.full(3, 0.5)) < stiffness_fraction(p, qdot, np.zeros(3)))


def test_same_laws_run_on_an_analytic_2d_cspace():
    """The paper's 2-D C-space simulation (Section V) on the same controller code. Static
    ellipse: no collision, the target reached, and static, MD and PD give one path.
    Moving ellipse: the static C-force collides, MD and PD avoid it and reach the target."""
    from agents.paper.cspace2d import MOVING, STATIC, simulate

    assert simulate("none", STATIC).collided
    static = {v: simulate(v, STATIC) for v in ("static", "md", "pd", "cog")}
    for v, r in static.items():
        assert r.reached and not r.collided, v
    np.testing.assert_allclose(static["md"].path_rad, static["static"].path_rad)
    np.testing.assert_allclose(static["pd"].path_rad, static["static"].path_rad)
    assert simulate("static", MOVING).collided
    for v in ("md", "pd"):
        r = simulate(v, MOVING)
        assert r.reached and not r.collided, v


def test_unsigned_risk_does_not_cancel_inside_the_c_obstacle():
    """q surrounded by obstacle cells: F_RS cancels, the unsigned sum does not; CF-VST
    with the paper's risk returns to full stiffness, with the unsigned risk it softens."""
    from softarm_env.control import ArimotoController, BaselineController
    from softarm_env.control.cforce import unsigned_cforce

    step = 0.0873
    axis = np.arange(-3, 4) * step
    ring = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), -1).reshape(-1, 3)
    ring = ring[np.linalg.norm(ring, axis=1) > 1e-9]  # all cells around q = 0
    p = CForceConfig()
    assert np.linalg.norm(static_cforce(np.zeros(3), ring, p, DV)) < 1e-9
    assert np.all(unsigned_cforce(np.zeros(3), ring, p, DV) > 1.0)
    arimoto = ArimotoController(np.ones(3), np.ones(3))
    fractions = {}
    for risk in ("cforce", "unsigned_cforce"):
        law = replace(PRESETS["cf_vstb"], risk=risk)
        ctrl = BaselineController(arimoto, replace(p, variant="static"), law, 0.01, DV)
        fractions[risk] = ctrl.command(np.zeros(3), np.zeros(3), np.zeros(3), ring).stiffness_fraction
    np.testing.assert_allclose(fractions["cforce"], 1.0)
    np.testing.assert_allclose(fractions["unsigned_cforce"], 0.30)
