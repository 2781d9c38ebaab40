# Head-on encounter of two tankers in a bounded harbour approach with one obstacle.
# tests/test_builder.py builds the same scenario with ScenarioBuilder and compares.
scenarios:
  head_on:
    ships:
      - id: own
        preset: oil_tanker
        position: [1000, 2000]
        heading_deg: 0
        speed_kn: 12
        destination: [5000, 2000]
        waypoints: [[3000, 2100]]
        autopilot: true
        agent: keep_course
      - id: target
        preset: oil_tanker
        position: [5000, 2050]
        heading_deg: 180
        speed_kn: 10
        destination: [1000, 2050]
        autopilot: true
map: {image: null, scale: 0.1, size: [800, 600], offset: [0, 0]}
land:
  - [[3000, 4000], [3400, 4000], [3400, 4600], [3000, 4600]]
simulation: {dt_s: 1.0, max_steps: 1200, seed: 3}
