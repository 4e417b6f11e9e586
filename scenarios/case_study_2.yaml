# Case study 2 of the paper (Section IV-C; DESIGN.md §4), in simulation.
# Hierarchy: (1) limits of joints 2, 4, 6; (2) six virtual walls keeping the end effector in
# x, y in [-0.5, 0.5] m, z in [0.2, 0.9] m; (3) obstacle avoidance at the three control points
# (minimum distance 0.35 m); (4) end-effector position, held at its initial value.
# A person walks up, reaches for the arm's hand, wrist and elbow and pushes it toward the
# walls; the arm moves away and its end effector stays inside the box; then the person steps
# back and the arm returns to its initial position.
name: case_study_2
description: "Paper case study 2: hold the end effector while a person pushes the arm toward the walls"
duration_s: 60
seed: 2
control_rate_hz: 100

robot:
  urdf: ../robots/j2s7s300.urdf
  q0: [4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88]   # Jaco2 "Home": end effector at [0.27, -0.21, 0.50]
  velocity_lag_s: 0.02

controller:
  solver: bounded
  insert_beyond_safety: true   # a task beyond its safety threshold is always inserted (see README)
  control_points: paper
  hierarchy:
    - name: joint_limits
      tasks:
        - type: joint_limit
          joints: [j2s7s300_joint_2, j2s7s300_joint_4, j2s7s300_joint_6]
          safety_margin_rad: 0.05
          epsilon_rad: 0.05
          gain: 1.0
    - name: virtual_walls
      tasks:
        - type: walls_box          # six walls named wall_x_min ... wall_z_max
          min: [-0.5, -0.5, 0.2]
          max: [0.5, 0.5, 0.9]
          safety_distance_m: 0.0    # the end effector is held at the wall planes themselves
          epsilon_m: 0.05           # activation 5 cm inside the box
          physical_distance_m: -0.02
          gain: 2.0
    - name: obstacle_avoidance
      tasks:
        - type: obstacle
          safety_distance_m: 0.35
          epsilon_m: 0.05
          physical_distance_m: 0.20
          gain: 4.0
    - name: end_effector
      tasks:
        - type: position
          name: ee_position
          gain: 1.0

goal:
  task: ee_position
  hold: true            # keep the initial end-effector position

perception:
  rho_m: 0.5
  self_filter: {scale: 1.0, padding_m: 0.03, tolerance_m: 0.05}

cameras:
  - name: kinect2
    pose: {eye: [2.1, 0.1, 1.1], target: [0.0, 0.05, 0.5]}
    rate_hz: 30
    noise: {sigma_at_1m_m: 0.0015, exponent: 2.0, quantization_m: 0.001, min_range_m: 0.5, max_range_m: 4.5}

scene:
  planes:
    - {name: floor, point: [0, 0, -0.75], normal: [0, 0, 1]}
  objects:
    - {name: post, type: cylinder, radius: 0.1, length: 0.75, position: [0.0, 0.0, -0.375]}

people:
  - name: pusher
    height_m: 1.75
    ground_z_m: -0.75
    timeline:
      - {t: 0, position: [0.2, 1.6], yaw_deg: -90, left_hand: rest, right_hand: rest}
      - {t: 3, position: [0.2, 1.6], left_hand: rest, right_hand: rest}
      - {t: 6, position: [0.2, 0.95]}
      # Reach for the arm's hand (joint 7 origin near [0.11, -0.17, 0.51]) and push it toward y = -0.5.
      - {t: 8, left_hand: rest}
      - {t: 14, left_hand: [0.2, 0.12, 0.52]}
      - {t: 20, left_hand: [0.2, 0.0, 0.52]}
      - {t: 23, left_hand: rest}
      # Reach for the wrist (joint 6) and push it toward x = +0.5.
      - {t: 24, right_hand: rest}
      - {t: 30, right_hand: [-0.1, 0.2, 0.55]}
      - {t: 35, right_hand: [-0.05, 0.1, 0.55]}
      - {t: 38, right_hand: rest}
      # Reach for the elbow (joint 4 origin near [0.0, 0.12, 0.67]).
      - {t: 39, left_hand: rest}
      - {t: 44, left_hand: [0.05, 0.45, 0.8]}
      - {t: 48, left_hand: rest}
      # Step back: the arm returns to its initial position.
      - {t: 49, position: [0.2, 0.95]}
      - {t: 52, position: [0.2, 1.6]}
