format: armcal.marker_map
format_version: 2
name: plane_and_poses
dictionary: DICT_4X4_50
marker_size: 0.05
markers:
  - {id: 1, x: 0, y: 0, rotation: 0.3}
  - {id: 2, x: 0.1, y: 0}
  - {id: 3, position: [0.5, 0.2, -0.1], rpy: [3.14159, 1.5707963267948966, -0.2]}
