# Crossing from the left (thesis 5.7.3, COLREG Rules 15 and 17): the target comes from port, so it
# is the give-way vessel and the own ship stands on.
scenarios:
  crossing_left:
    ships:
      - {id: own, preset: oil_tanker, position: [0, 0], heading_deg: 0, speed_kn: 12,
         destination: [7000, 0], autopilot: true}
      - {id: target, preset: oil_tanker, position: [3500, -3500], heading_deg: 90, speed_kn: 12,
         destination: [3500, 3500], autopilot: true}
simulation: {dt_s: 1.0, max_steps: 1200}
