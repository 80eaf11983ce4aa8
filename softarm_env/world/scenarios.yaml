# Scenario library: people in the workspace and their scripted motions (data, not code).
# Positions in metres in the world frame (arm base at the origin, arm along +x at q = 0).
# A person has `parts` (any of hand, forearm, upper_arm, head, torso), a shoulder
# position (where the person's arm chain starts), a wrist position, and a motion that
# moves either the wrist ("hand": the rest stays, elbow by inverse kinematics) or the whole
# person rigidly ("body"). Motion kinds: static, approach (start -> end at speed, then stop),
# pass_through (start -> end -> beyond at constant speed), reach_and_retreat (start -> end,
# hold, back), random_waypoints (seeded waypoints in a box at speed).
# `fixed_bodies` are static boxes (a table, a wall) that can clamp the arm or a hand.
empty:
  people: []

# A forearm and hand held up from below, beside the path of a yaw sweep at q = (., 0.5, 0.3):
# the (unseen) upper arm horizontal from the shoulder, the forearm upright from z = 0.16 m.
static_hand:
  people:
    - parts: [hand, forearm]
      shoulder_m: [0.73, 0.0, 0.16]
      wrist_m: [0.45, 0.0, 0.42]
      motion: {kind: static}

# A hand and forearm coming from the -y side towards the arm held at q = (0, 0.3, 0),
# stopping where the forearm was; slow (the C-force has time to act) and fast.
hand_approach_slow:
  people:
    - parts: [hand, forearm]
      shoulder_m: [0.5, -1.0, 0.45]
      wrist_m: [0.5, -0.6, 0.42]
      motion: {kind: approach, moves: body, end_m: [0.5, -0.38, 0.45], speed_m_per_s: 0.1, start_delay_s: 0.2}

hand_approach_fast:
  people:
    - parts: [hand, forearm]
      shoulder_m: [0.5, -1.0, 0.45]
      wrist_m: [0.5, -0.6, 0.42]
      motion: {kind: approach, moves: body, end_m: [0.5, -0.38, 0.45], speed_m_per_s: 1.5, start_delay_s: 0.2}

# A hand lying on a table under the arm: moving from q = (0, 0.6, 0) to (0, -0.2, 0), the
# arm clamps the hand against the table.
hand_clamp:
  people:
    - parts: [hand]
      shoulder_m: [0.45, -0.64, 0.24]
      wrist_m: [0.45, -0.1, 0.24]
      motion: {kind: static}
  fixed_bodies:
    - position_m: [0.45, 0.0, 0.1]
      half_extents_m: [0.12, 0.2, 0.1]

# A forearm and hand held up across the path of the yaw sweep at q = (., 0.5, 0.3): with
# the C-force kept out of the torque (controller.cforce_in_torque: false) the arm crashes
# into it, as in the paper's VST crash tests. The (unseen) upper arm horizontal from the
# shoulder, the forearm upright from z = 0.30 m (as static_hand's, under the corrected elbow).
hand_block:
  people:
    - parts: [hand, forearm]
      shoulder_m: [0.73, 0.0, 0.30]
      wrist_m: [0.45, 0.0, 0.56]
      motion: {kind: static}

person_pass_through:
  people:
    - parts: [hand, forearm, upper_arm, head, torso]
      shoulder_m: [0.6, -1.2, 1.35]
      wrist_m: [0.55, -0.75, 1.0]
      motion: {kind: pass_through, moves: body, end_m: [0.6, 0.8, 1.35], speed_m_per_s: 0.5}

reach_and_retreat:
  people:
    - parts: [hand, forearm, upper_arm, head, torso]
      shoulder_m: [0.3, -0.75, 1.35]
      wrist_m: [0.3, -0.6, 1.0]
      motion: {kind: reach_and_retreat, moves: hand, end_m: [0.35, -0.15, 0.6], speed_m_per_s: 0.5, hold_s: 1.0}

random_waypoints:
  people:
    - parts: [hand, forearm, upper_arm]
      shoulder_m: [0.4, -0.85, 0.8]
      wrist_m: [0.4, -0.5, 0.5]
      motion: {kind: random_waypoints, moves: hand, speed_m_per_s: 0.4, n_waypoints: 6,
               box_low_m: [0.1, -0.55, 0.2], box_high_m: [0.65, 0.1, 0.8]}
