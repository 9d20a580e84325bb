# What the simulated cell knows about this scan and the robot does not.
parts:
  - {id: 2, object: t_part, visible_fraction: 0.842795, silhouette_pixels: 229}
  - {id: 3, object: t_part, visible_fraction: 0.542484, silhouette_pixels: 153}
  - {id: 4, object: t_part, visible_fraction: 0.926407, silhouette_pixels: 231}
  - {id: 5, object: t_part, visible_fraction: 0.263374, silhouette_pixels: 243}
  - {id: 6, object: t_part, visible_fraction: 0.929688, silhouette_pixels: 256}
  - {id: 7, object: t_part, visible_fraction: 0.567347, silhouette_pixels: 245}
  - {id: 8, object: t_part, visible_fraction: 0.949367, silhouette_pixels: 237}
  - {id: 9, object: t_part, visible_fraction: 0.984733, silhouette_pixels: 262}
  - {id: 10, object: t_part, visible_fraction: 0.829545, silhouette_pixels: 264}
  - {id: 11, object: t_part, visible_fraction: 0.55102, silhouette_pixels: 245}
  - {id: 12, object: t_part, visible_fraction: 0.962547, silhouette_pixels: 267}
  - {id: 13, object: t_part, visible_fraction: 0.959514, silhouette_pixels: 247}
  - {id: 14, object: t_part, visible_fraction: 0.928826, silhouette_pixels: 281}
estimates:
  - {part: 2, error: none, translation_error: 0, rotation_error: 0}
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
