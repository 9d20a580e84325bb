# What the simulated cell knows about this scan and the robot does not.
parts:
  - {id: 1, object: t_part, visible_fraction: 0.676856, silhouette_pixels: 229}
  - {id: 2, object: t_part, visible_fraction: 0.843478, silhouette_pixels: 230}
  - {id: 3, object: t_part, visible_fraction: 0.54902, silhouette_pixels: 153}
  - {id: 4, object: t_part, visible_fraction: 0.897233, silhouette_pixels: 253}
  - {id: 5, object: t_part, visible_fraction: 0.263374, silhouette_pixels: 243}
  - {id: 6, object: t_part, visible_fraction: 0.922179, silhouette_pixels: 257}
  - {id: 7, object: t_part, visible_fraction: 0.57377, silhouette_pixels: 244}
  - {id: 8, object: t_part, visible_fraction: 0.870588, silhouette_pixels: 255}
  - {id: 9, object: t_part, visible_fraction: 0.996169, silhouette_pixels: 261}
  - {id: 10, object: t_part, visible_fraction: 0.833962, silhouette_pixels: 265}
  - {id: 11, object: t_part, visible_fraction: 0.552846, silhouette_pixels: 246}
  - {id: 12, object: t_part, visible_fraction: 0.962264, silhouette_pixels: 265}
  - {id: 13, object: t_part, visible_fraction: 0.959514, silhouette_pixels: 247}
  - {id: 14, object: t_part, visible_fraction: 0.927536, silhouette_pixels: 276}
estimates:
  - {part: 1, error: none, translation_error: 0, rotation_error: 0}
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
