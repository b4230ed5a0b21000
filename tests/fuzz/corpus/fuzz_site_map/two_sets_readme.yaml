sets:
  - id: 1
    translation_m: [0.3, 7.5, 0.5]
    yaw_deg: 0
    pitch_deg: 0
    roll_deg: 0
  - id: 2
    translation_m: [15, 14.7, 2.6]
    yaw_deg: -90
    leds:
      right_m: [0, -0.6, 0]
      front_m: [0.4, 0, 0.3]
      left_m: [0, 0.6, 0]
