# BOP object ids and camera placement for binpick (README, "BOP datasets").
objects: {1: t_part}
base_from_world:
  xyz: [0, 0, 0]
  quat_wxyz: [1, 0, 0, 0]
min_visible_fraction: 0.5
models_info: models/models_info.json
