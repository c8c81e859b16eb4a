format: armcal.run_config
format_version: 1
name: fuzz-seed-size
camera:
  file: tutorial_camera.yml
  image_size: [640, 480]
map: map.yaml
robot: robot.yaml
dataset: dataset
identification:
  refine_intrinsics: false
