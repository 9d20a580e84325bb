# What the simulated cell knows about this scan and the robot does not.
parts:
  - {id: 5, object: t_part, visible_fraction: 0.266393, silhouette_pixels: 244}
  - {id: 9, object: t_part, visible_fraction: 0.861111, silhouette_pixels: 252}
  - {id: 10, object: t_part, visible_fraction: 0.839695, silhouette_pixels: 262}
  - {id: 11, object: t_part, visible_fraction: 0.546939, silhouette_pixels: 245}
  - {id: 12, object: t_part, visible_fraction: 0.952941, silhouette_pixels: 255}
  - {id: 13, object: t_part, visible_fraction: 0.955823, silhouette_pixels: 249}
  - {id: 14, object: t_part, visible_fraction: 0.923358, silhouette_pixels: 274}
estimates:
  - {part: 9, error: none, translation_error: 0, rotation_error: 0}
  - {part: 10, error: none, translation_error: 0, rotation_error: 0}
  - {part: 11, error: none, translation_error: 0, rotation_error: 0}
  - {part: 12, error: none, translation_error: 0, rotation_error: 0}
  - {part: 13, error: none, translation_error: 0, rotation_error: 0}
  - {part: 14, error: none, translation_error: 0, rotation_error: 0}
