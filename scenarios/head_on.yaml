# Head-on encounter (thesis 5.7.2, COLREG Rule 14): two tankers on reciprocal courses.
# Both steer by plain autopilot here (no avoidance), so they meet; agents must alter to starboard.
scenarios:
  head_on:
    ships:
      - {id: own, preset: oil_tanker, position: [0, 0], heading_deg: 0, speed_kn: 12,
         destination: [7000, 0], autopilot: true}
      - {id: target, preset: oil_tanker, position: [7000, 30], heading_deg: 180, speed_kn: 12,
         destination: [0, 30], autopilot: true}
simulation: {dt_s: 1.0, max_steps: 1200}
