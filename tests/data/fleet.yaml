# Two scenarios sharing the file-level map, land and simulation roots; the second is written as
# a bare list of ships and its boat gives every physics field itself (no preset).
scenarios:
  tanker_alone:
    ships:
      - {id: tanker, preset: oil_tanker, position: [0, 0], speed_kn: 8}
  boat_alone:
    - id: boat
      position: [100, 50]
      heading_deg: 45
      speed_kn: 5
      length_m: 16
      width_m: 5.34
      mass_t: 36
      speed_max_kn: 18
      speed_min_kn: -8.8
      rudder_area_m2: 0.4
      rudder_coef: 3000.0
      rudder_hard_over_s: 9.8
      prop_coef: 500.0
      prop_diameter_m: 0.95
      rpm_max: 1049.7
      rpm_min: -1050
      model_params: {}
land:
  - [[500, 500], [600, 500], [600, 600]]
  - [[-200, -200], [-100, -200], [-150, -100]]
simulation:
  dt_s: 0.5
  max_steps: 100
  seed: 11
