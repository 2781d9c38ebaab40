# Overtaking (thesis 5.7.1, COLREG Rule 13): a faster tanker comes up astern of a slower one.
scenarios:
  overtaking:
    ships:
      - {id: own, preset: oil_tanker, position: [0, 0], heading_deg: 0, speed_kn: 15,
         destination: [9000, 0], autopilot: true}
      - {id: target, preset: oil_tanker, position: [1500, 0], heading_deg: 0, speed_kn: 7,
         target_speed_kn: 7, destination: [9000, 0], autopilot: true}
simulation: {dt_s: 1.0, max_steps: 1500}
