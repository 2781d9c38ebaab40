# Crossing from the right (thesis 5.7.3, COLREG Rule 15): the target comes from starboard, so the
# own ship is the give-way vessel and must pass astern of it.
scenarios:
  crossing_right:
    ships:
      - {id: own, preset: oil_tanker, position: [0, 0], heading_deg: 0, speed_kn: 12,
         destination: [7000, 0], autopilot: true}
      - {id: target, preset: oil_tanker, position: [3500, 3500], heading_deg: 270, speed_kn: 12,
         destination: [3500, -3500], autopilot: true}
simulation: {dt_s: 1.0, max_steps: 1200}
