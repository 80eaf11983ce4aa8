"""agents.evaluation.video: the side-by-side panels, their plots, the framing and the command's checks
(perception off, short episodes, small pictures)."""

import numpy as np
import pytest

from agents.evaluation.video import (
    Panel,
    TimePlot,
    compose,
    fit_camera,
    in_view,
    main,
    record,
    record_panels,
)


@pytest.fixture
def small_cfg(tmp_path):
    cfg = tmp_path / "env.yaml"
    cfg.write_text("perception: {enabled: false}\nrender: {width_px: 80, height_px: 60}\n")
    return str(cfg)


def test_beside_runs_the_same_episode_and_puts_two_panels_side_by_side(small_cfg):
    panels = record_panels(
        "escape", "reach_and_retreat", seed=0, every=10, env_config=small_cfg, seconds=0.2, beside="baseline"
    )
    a, b = panels
    assert [p.name for p in panels] == ["escape", "baseline"]
    # the same scenario and seed: the same person, start and target, so the same first picture
    np.testing.assert_array_equal(a.part_pos[0], b.part_pos[0])
    np.testing.assert_array_equal(a.q[0], b.q[0])
    np.testing.assert_array_equal(a.frames[0], b.frames[0])
    frames = compose(panels, plot=True, titles=True)
    assert len(frames) == max(len(a.q), len(b.q)) >= 3
    height, width = frames[0].shape[:2]
    assert width == 2 * 80 and height > 60 + 30  # title, picture and plot, twice across
    assert a.out_of_view == b.out_of_view == 0


def _red_pixels(img):
    rgb = img.astype(int)
    return int(((rgb[..., 0] > 180) & (rgb[..., 1] < 90) & (rgb[..., 2] < 90)).sum())


def test_the_plot_shows_the_force_up_to_the_cursor():
    t = list(np.arange(0, 101) * 0.01)
    quiet = Panel("quiet", time_s=t, force_n=[0.0] * 101, stiffness=[np.ones(3)] * 101)
    hit = Panel("hit", time_s=t, force_n=[0.0] * 50 + [30.0] * 51, stiffness=[np.ones(3)] * 101)
    plot_quiet, plot_hit = (TimePlot(p, 240, 120, 1.0, 40.0) for p in (quiet, hit))
    assert plot_quiet.image(40).shape == (120, 240, 3)
    np.testing.assert_array_equal(plot_quiet.image(40), plot_hit.image(40))  # before the contact: the same
    assert _red_pixels(plot_hit.image(100)) > _red_pixels(plot_quiet.image(100)) + 50  # the force's curve rises
    assert _red_pixels(plot_hit.image(100)) > _red_pixels(plot_hit.image(60))  # and grows with the time shown


@pytest.mark.parametrize(
    "scenario", ["static_hand", "hand_approach_fast", "hand_clamp", "person_pass_through", "reach_and_retreat"]
)
def test_the_fitted_camera_holds_the_whole_person_and_arm(small_cfg, scenario):
    import pybullet as pb

    (panel,) = record_panels("baseline", scenario, seed=1, every=5, env_config=small_cfg, seconds=0.1)
    assert panel.out_of_view == 0 and all(near.all() for near in panel.part_near)
    # the check agrees with pybullet's own camera: every part's centre projects inside the
    # picture, and the scene fills it
    rc = panel.camera
    view = pb.computeViewMatrixFromYawPitchRoll(
        list(rc.camera_target_m), rc.camera_distance_m, rc.camera_yaw_deg, rc.camera_pitch_deg, 0.0, 2
    )
    proj = pb.computeProjectionMatrixFOV(rc.vertical_fov_deg, rc.width_px / rc.height_px, rc.near_m, rc.far_m)
    centres = np.concatenate(panel.part_pos)
    clip = np.c_[centres, np.ones(len(centres))] @ np.array(view).reshape(4, 4) @ np.array(proj).reshape(4, 4)
    ndc = clip[:, :2] / clip[:, 3:]
    assert np.abs(ndc).max() < 0.95
    rgb = panel.frames[0].astype(int)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    skin = (r > g) & (g > b) & (b > 60) & (r - b > 40)  # the people's shaded skin (not the orange arm, the grey floor)
    assert skin.sum() > 10


def test_fit_camera_puts_spheres_just_inside_the_picture():
    from softarm_env.config import RenderConfig

    rng = np.random.default_rng(0)
    centres, radii = rng.uniform(-1, 1, (50, 3)) + [0.3, 0.0, 0.8], rng.uniform(0.0, 0.2, 50)
    rc = fit_camera(RenderConfig(width_px=160, height_px=90), centres, radii, yaw_deg=-20.0, margin=0.05)
    assert in_view(centres, radii, rc).all()
    assert not in_view(centres, radii + 0.05, rc).all()  # tight: a little larger no longer fits


def test_a_single_policy_with_its_plot_and_a_strip_down_for_two(small_cfg, tmp_path):
    import imageio.v2 as imageio

    from agents.evaluation.video import STRIP_FRAMES

    gif = tmp_path / "one.gif"
    n = record("baseline", gif, "static_hand", 0, 10, small_cfg, 0.2, plot=True)
    frames = imageio.mimread(gif)
    assert n == len(frames) and frames[0].shape[1] == 80 and frames[0].shape[0] > 60
    png = tmp_path / "two.png"
    record("baseline", png, "static_hand", 0, 10, small_cfg, 0.2, beside="baseline")
    strip = imageio.imread(png)
    assert strip.shape[1] == 2 * 80 and strip.shape[0] == STRIP_FRAMES * frames[0].shape[0]


def test_bad_input_exits_naming_the_value(tmp_path, small_cfg):
    with pytest.raises(SystemExit, match="nowhere"):
        main(["--scenario", "nowhere", "--env-config", small_cfg, "--out", str(tmp_path / "x.gif")])
    with pytest.raises(SystemExit, match="--every 0"):
        main(["--every", "0", "--out", str(tmp_path / "x.gif")])
    with pytest.raises(SystemExit, match="nonsense"):
        main(["--beside", "nonsense", "--env-config", small_cfg, "--out", str(tmp_path / "x.gif")])
    kept = tmp_path / "kept.gif"
    kept.write_bytes(b"old")
    with pytest.raises(SystemExit, match="overwrite"):
        main(["--out", str(kept)])
    assert kept.read_bytes() == b"old"
