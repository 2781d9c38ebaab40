# Zig-zag 20/20 (thesis 5.5.5-5.5.6): rudder 20 deg to starboard; at 20 deg heading change,
# rudder 20 deg to port; at -20 deg, back to starboard; and so on.
scenarios:
  zigzag_tanker:
    ships:
      - id: tanker
        preset: oil_tanker
        position: [0, 0]
        heading_deg: 0
        speed_kn: 15.6
        orders: &zigzag20
          - {at_s: 0, rudder_deg: 20}
          - {when_heading_change_deg: 20, rudder_deg: -20}
          - {when_heading_change_deg: -20, rudder_deg: 20}
          - {when_heading_change_deg: 20, rudder_deg: -20}
          - {when_heading_change_deg: -20, rudder_deg: 20}
          - {when_heading_change_deg: 20, rudder_deg: 0}
  zigzag_lifeboat:
    ships:
      - id: lifeboat
        preset: lifeboat
        position: [0, 0]
        heading_deg: 0
        speed_kn: 18
        orders: *zigzag20
simulation:
  dt_s: 1.0
  max_steps: 1200
