# Shared autonomy around obstacles: the assist helps a novice or a tired scripted
# human (a preset drawn per episode) past the obstacles on the contour.
id: TeleopGym/AssistedContour-v4
config:
  world: {type: obstacles}
  human_presets: [novice, fatigued]
