# What the simulated cell knows about this scan and the robot does not.
parts:
  - {id: 5, object: t_part, visible_fraction: 0.270492, silhouette_pixels: 244}
  - {id: 10, object: t_part, visible_fraction: 0.835249, silhouette_pixels: 261}
  - {id: 11, object: t_part, visible_fraction: 0.546939, silhouette_pixels: 245}
  - {id: 12, object: t_part, visible_fraction: 0.952941, silhouette_pixels: 255}
  - {id: 13, object: t_part, visible_fraction: 0.959677, silhouette_pixels: 248}
  - {id: 14, object: t_part, visible_fraction: 0.923077, silhouette_pixels: 273}
estimates:
  - {part: 10, error: none, translation_error: 0, rotation_error: 0}
  - {part: 11, error: none, translation_error: 0, rotation_error: 0}
  - {part: 12, error: none, translation_error: 0, rotation_error: 0}
  - {part: 13, error: none, translation_error: 0, rotation_error: 0}
  - {part: 14, error: none, translation_error: 0, rotation_error: 0}
