# What the simulated cell knows about this scan and the robot does not.
parts:
  - {id: 5, object: t_part, visible_fraction: 0.26749, silhouette_pixels: 243}
  - {id: 7, object: t_part, visible_fraction: 0.596708, silhouette_pixels: 243}
  - {id: 8, object: t_part, visible_fraction: 0.953586, silhouette_pixels: 237}
  - {id: 9, object: t_part, visible_fraction: 0.861111, silhouette_pixels: 252}
  - {id: 10, object: t_part, visible_fraction: 0.840304, silhouette_pixels: 263}
  - {id: 11, object: t_part, visible_fraction: 0.542857, silhouette_pixels: 245}
  - {id: 12, object: t_part, visible_fraction: 0.966038, silhouette_pixels: 265}
  - {id: 13, object: t_part, visible_fraction: 0.959839, silhouette_pixels: 249}
  - {id: 14, object: t_part, visible_fraction: 0.923636, silhouette_pixels: 275}
estimates:
  - {part: 7, error: none, translation_error: 0, rotation_error: 0}
  - {part: 8, error: none, translation_error: 0, rotation_error: 0}
  - {part: 9, error: none, translation_error: 0, rotation_error: 0}
  - {part: 10, error: none, translation_error: 0, rotation_error: 0}
  - {part: 11, error: none, translation_error: 0, rotation_error: 0}
  - {part: 12, error: none, translation_error: 0, rotation_error: 0}
  - {part: 13, error: none, translation_error: 0, rotation_error: 0}
  - {part: 14, error: none, translation_error: 0, rotation_error: 0}
