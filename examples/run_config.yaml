# An armcal run config for a real capture (docs/formats/run_config.md, docs/user_guide.md).
# Layout this config expects beside it:
#   calib/       chessboard photos taken with the arm's camera at its working focus (20-70 images)
#   map.yaml     the printed map (armcal map make ... -o map.yaml; check the print with the vernier)
#   capture/     the arm dataset: capture/dataset.yaml + capture/images/*.png (docs/formats/dataset.md)
# Run:  armcal run run_config.yaml -o out      then open out/report.html
format: armcal.run_config
format_version: 1
name: PhantomX Reactor, lab bench

camera:
  chessboard:
    images: [calib/]
    cols: 6          # inner corners of the paper's 7 x 9-square board
    rows: 8
    square: 0.020    # metres; measure your print

map: map.yaml                # or a preset: paper_a
robot: phantomx_reactor      # or your robot file (docs/formats/robot_model.md)
dataset: capture

validation:
  true_distance: 1.12        # camera to map origin, metres, measured with a tape (optional)

identification:
  loss: huber
  pixel_sigma: 0.2
  # joint_sigma_deg: 0.085   # default: the dataset's joint_resolution / sqrt(12)

report:
  thumbnails: 6
