"""Short versions of the paper's experiments: each claim the README's "Reproducing the paper"
section says holds."""

import numpy as np
import pytest

from agents import evaluate
from agents.paper import FIG12_CASES, hand_entering, stuck_episode, table_one


@pytest.fixture(scope="module")
def crash():
    return {m: evaluate.run("crash", "md", m)["impact"] for m in ("max", "min", "v_vst", "cf_vstb")}


@pytest.mark.slow
def test_table_one_orderings_in_the_crash(crash):
    peak = {m: r["peak_force_n"] for m, r in crash.items()}
    impulse = {m: r["impulse_after_impact_ns"] for m, r in crash.items()}
    assert peak["max"] == max(peak.values()) and impulse["max"] == max(impulse.values())
    assert peak["cf_vstb"] == min(peak.values()) and impulse["cf_vstb"] == min(impulse.values())
    assert impulse["min"] < impulse["max"]
    assert impulse["v_vst"] > 0.9 * impulse["max"]  # V-VST crashes as hard as MAX
    # the risk that does not cancel inside the C-obstacle: CF-VSTb well below MAX (README: 0.26x;
    # the paper's 0.05x is not reached)
    assert impulse["cf_vstb"] < 0.3 * impulse["max"]


@pytest.mark.slow
def test_table_one_markdown_has_ratios_to_max(crash):
    rows = [
        {"method": m, "crash_peak_n": r["peak_force_n"], "crash_impulse_3s_ns": r["impulse_after_impact_ns"]}
        for m, r in crash.items()
    ]
    rows.append({**rows[-1], "method": "cf_vsta"})
    md = table_one(rows)
    assert "| MAX | 175.7 |" in md and md.count("\n") == 6
    min_row = next(line for line in md.splitlines() if line.startswith("| MIN"))
    ratio = crash["min"]["peak_force_n"] / crash["max"]["peak_force_n"]
    assert min_row.split(" | ")[4] == f"{ratio:.2f}" and min_row.split(" | ")[3] == "0.71"  # ours, the paper's


@pytest.mark.slow
def test_v_vst_is_stiff_when_slow_and_soft_when_fast():
    step = evaluate.run("step_response", "md", "v_vst")
    fraction = step["stiffness_fraction"].min(axis=1)
    assert fraction.min() < 0.72  # at its 68 % floor while fast
    assert fraction[-1] > 0.99  # stiff again at rest
    stiff = evaluate.run("step_response", "md", "max")
    assert step["error_rad"].mean() > stiff["error_rad"].mean()  # softer tracks worse


@pytest.mark.slow
def test_fig12_a_quasi_static_hand_is_avoided_and_a_fast_one_hits(tmp_path):
    slow, fast = (hand_entering(case, tmp_path / "scene.yaml") for case in FIG12_CASES.values())
    assert slow["impact"]["peak_force_n"] == 0.0 and slow["reached_s"] is not None
    assert fast["impact"]["peak_force_n"] > 50.0 and fast["reached_s"] is not None
    assert fast["stiffness_fraction"].min() < 0.7  # CF-VST softened the arm for the hit
    assert fast["withdrawals"] >= 1 and slow["withdrawals"] == 0  # the hit hand pulled back


@pytest.mark.slow
def test_cf_vst_keeps_max_free_motion_performance():
    cf, stiff = (evaluate.run("step_response", "md", m)["error_rad"] for m in ("cf_vsta", "max"))
    np.testing.assert_array_equal(cf, stiff)  # nothing near: CF-VST is MAX


@pytest.mark.slow
def test_fig11_finds_a_local_minimum_of_the_c_force_field():
    import gymnasium as gym

    env = gym.make(
        "SoftArmHRC-v0", config={"people": {"scenario": "static_hand"}, "task": {"time_limit_s": 8.0}}, render_mode="rgb_array"
    )
    s = stuck_episode(env, 10)
    occupied = stuck_episode(env, 3)
    env.close()
    assert s is not None and s["kind"] == "local minimum"
    assert np.linalg.norm(s["cforce_nm"]) > 0.5 and s["distance_to_target_rad"] > 0.3
    # seed 3's target lies inside the hand: no controller could reach it
    assert occupied is not None and occupied["kind"] == "target occupied" and occupied["target_clearance_m"] < 0.0
