format: armcal.dataset
format_version: 1
camera: camera.yaml
map: map.yaml
setup: eye_to_hand
pose_units: {length: mm, angle: deg}
pose_sigma: {position: 0.2, rotation: 0.02}
samples:
  - name: s000
    image: images/s000.png
    base_T_tool: [1, 0, 0, 400, 0, 1, 0, -50, 0, 0, 1, 300, 0, 0, 0, 1]
  - name: s001
    image: images/s001.png
    tool_position: [412.3, -80.1, 305.0]
    tool_quaternion: [0.0, 0.7071068, 0.0, 0.7071068]
  - name: s002
    image: images/s002.png
    tool_position: [400.0, -60.0, 300.0]
    tool_rpy: [180.0, 0.0, 90.0]
    role: held_out
  - name: s003
    image: images/s003.png
    tool_position: [390.0, -55.0, 310.0]
    tool_rotation_vector: [180.0, 0.0, 0.0]
    q: [1, 2, 3, 4, 5]
