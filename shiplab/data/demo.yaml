# The demo run of `shiplab demo`: a tanker and a lifeboat cross; both steer by autopilot.
scenarios:
  demo_crossing:
    ships:
      - id: tanker
        preset: oil_tanker
        position: [0, 0]
        heading_deg: 0
        speed_kn: 12
        destination: [6000, 1500]
        waypoints: [[3000, 0]]
        autopilot: true
      - id: lifeboat
        preset: lifeboat
        position: [2500, -1500]
        heading_deg: 90
        speed_kn: 10
        destination: [2000, 2500]
        autopilot: true
simulation:
  dt_s: 1.0
  max_steps: 1500
  seed: 0
