sets:
  - id: 3
    translation_m: [0, 0, 0]
  - id: 3
    translation_m: [0.5, 0, 0]
    pitch_deg: 90
    extra: 1
