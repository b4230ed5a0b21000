sets:
  - {id: 0, translation_m: [0, 0, 0]}
