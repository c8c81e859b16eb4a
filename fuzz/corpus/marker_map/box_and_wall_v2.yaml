# A 3-D map (version 2): sheets with poses, markers placed alone, units.
format: armcal.marker_map
format_version: 2
name: box_and_wall
dictionary: DICT_6X6_250
units: cm
marker_size: 7
markers:
  - {id: 18, position: [27, -5, 4], rpy_deg: [0, 35, 0], size: 6}
  - {id: 19, map_T_marker: [0.8191520442889918, 0, -0.573576436351046, -27,  0, 1, 0, -5,  0.573576436351046, 0, 0.8191520442889918, 4,  0, 0, 0, 1], size: 6}
sheets:
  - name: wall
    position: [0, 0, 0]
    grid: {cols: 4, rows: 3, first_id: 0, pitch: [10, 10], order: row}
  - name: box_front
    position: [0, -22.5, 15]
    rpy: [0, 0, 0]
    markers:
      - {id: 12, x: -5, y: 0}
      - {id: 13, x: 5, y: 0, rotation_deg: 90}
  - name: box_top
    position: [0, -15, 7.5]
    rpy_deg: [-90, 0, 0]
    marker_size: 6
    markers:
      - {id: 14, x: -5, y: 0}
      - {id: 15, x: 5, y: 0}
  - name: box_right
    map_T_sheet: [0, 0, 1, 10,  0, 1, 0, -22.5,  -1, 0, 0, 7.5,  0, 0, 0, 1]
    markers:
      - {id: 16, x: 0, y: 0}
