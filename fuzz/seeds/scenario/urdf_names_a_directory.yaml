name: fuzz_small
duration_s: 0.05
seed: 3
robot:
  urdf: !./robots/j2s7s300.urdf
  q0: [4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88]
controller:
  control_points: paper
  hierarchy:
    - name: limits
      tasks:
        - type: joint_limit
          joints: [j2s7s300_joint_2, j2s7s300_joint_4, j2s7s300_joint_6]
    - name: obstacles
      tasks:
        - {type: obstacle, safety_distance_m: 0.35, epsilon_m: 0.05, physical_distance_m: 0.2}
    - name: ee
      tasks:
        - {type: position, name: ee_position}
goal: {task: ee_position, position: [0.3, 0.3, 0.6]}
cameras:
  - name: small
    intrinsics: {width: 64, height: 53, fx: 46, fy: 46, cx: 32, cy: 26}
    pose: {eye: [1.6, 1.6, 1.3], target: [0.0, 0.35, 0.45]}
people:
  - name: p
    timeline:
      - {t: 0, position: [0.0, 1.45], yaw_deg: -90}
      - {t: 0.03, position: [0.1, 1.3]}
safety: {perception_timeout_s: 0.1, unknown_space: {max_lost_fraction: 0.5}}
faults:
  drop_frames: {probability: 0.3, windows: [[0.01, 0.02]]}
  stall_camera: [[0.02, 0.03]]
  noise_bursts: [{t: [0.0, 0.05], sigma_m: 0.01, invalid_fraction: 0.1}]
  block_camera: [{t: [0.03, 0.04], depth_m: 0.0, coverage: 0.5}]
  joint_state: [{t: [0.02, 0.03], joint: 1, offset_rad: 0.2}]
  calibration_error: {translation_m: [0.01, 0, 0],µ rotation_deg: [,0 0, 0.5]}
