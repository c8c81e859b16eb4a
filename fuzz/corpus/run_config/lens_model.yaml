format: armcal.run_config
format_version: 1
name: fuzz-seed-lens
camera:
  chessboard: {images: [calib/], cols: 9, rows: 6, square: 0.025, model: fisheye}
map: paper_a
robot: phantomx_reactor
dataset: dataset
