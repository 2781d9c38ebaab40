# Turning circle (thesis 5.5.1-5.5.2): steady full ahead, rudder ordered hard to starboard at t = 0.
# Pilot cards (deep water): tanker advance 4.56 cbl, transfer 2.71 cbl, tactical diameter 6.55 cbl;
# lifeboat 0.46 / 0.21 / 0.48 cbl (1 cable = 185.2 m).
scenarios:
  turning_circle_tanker:
    ships:
      - id: tanker
        preset: oil_tanker
        position: [0, 0]
        heading_deg: 0
        speed_kn: 15.6
        orders:
          - {at_s: 0, rudder_deg: 35}
  turning_circle_lifeboat:
    ships:
      - id: lifeboat
        preset: lifeboat
        position: [0, 0]
        heading_deg: 0
        speed_kn: 18
        orders:
          - {at_s: 0, rudder_deg: 35}
simulation:
  dt_s: 1.0
  max_steps: 900
