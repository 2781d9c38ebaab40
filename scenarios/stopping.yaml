# Crash stop (thesis 5.5.3-5.5.4): steady full ahead, engine ordered full astern at t = 0.
# Pilot cards: tanker FAH to FAS 355.6 s, head reach 6.44 cbl; lifeboat 7.25 s, 0.22 cbl.
scenarios:
  stopping_tanker:
    ships:
      - id: tanker
        preset: oil_tanker
        position: [0, 0]
        heading_deg: 0
        speed_kn: 15.6
        orders:
          - {at_s: 0, engine: -1.0}
  stopping_lifeboat:
    ships:
      - id: lifeboat
        preset: lifeboat
        position: [0, 0]
        heading_deg: 0
        speed_kn: 18
        orders:
          - {at_s: 0, engine: -1.0}
simulation:
  dt_s: 1.0
  max_steps: 500
