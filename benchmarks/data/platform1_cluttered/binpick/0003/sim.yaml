# What the simulated cell knows about this scan and the robot does not.
parts:
  - {id: 3, object: t_part, visible_fraction: 0.54902, silhouette_pixels: 153}
  - {id: 4, object: t_part, visible_fraction: 0.938865, silhouette_pixels: 229}
  - {id: 5, object: t_part, visible_fraction: 0.259259, silhouette_pixels: 243}
  - {id: 6, object: t_part, visible_fraction: 0.940678, silhouette_pixels: 236}
  - {id: 7, object: t_part, visible_fraction: 0.581967, silhouette_pixels: 244}
  - {id: 8, object: t_part, visible_fraction: 0.953586, silhouette_pixels: 237}
  - {id: 9, object: t_part, visible_fraction: 0.984615, silhouette_pixels: 260}
  - {id: 10, object: t_part, visible_fraction: 0.839695, silhouette_pixels: 262}
  - {id: 11, object: t_part, visible_fraction: 0.55102, silhouette_pixels: 245}
  - {id: 12, object: t_part, visible_fraction: 0.958647, silhouette_pixels: 266}
  - {id: 13, object: t_part, visible_fraction: 0.955466, silhouette_pixels: 247}
  - {id: 14, object: t_part, visible_fraction: 0.927798, silhouette_pixels: 277}
estimates:
  - {part: 3, error: none, translation_error: 0, rotation_error: 0}
  - {part: 4, error: none, translation_error: 0, rotation_error: 0}
  - {part: 6, error: none, translation_error: 0, rotation_error: 0}
  - {part: 7, error: none, translation_error: 0, rotation_error: 0}
  - {part: 8, error: none, translation_error: 0, rotation_error: 0}
  - {part: 9, error: none, translation_error: 0, rotation_error: 0}
  - {part: 10, error: none, translation_error: 0, rotation_error: 0}
  - {part: 11, error: none, translation_error: 0, rotation_error: 0}
  - {part: 12, error: none, translation_error: 0, rotation_error: 0}
  - {part: 13, error: none, translation_error: 0, rotation_error: 0}
  - {part: 14, error: none, translation_error: 0, rotation_error: 0}
