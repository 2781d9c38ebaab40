name: lifeboat
description: 16 m lifeboat, 36 t, two high-speed diesels (thesis appendix A.2, table 5.1)
ship:
  length_m: 16
  width_m: 5.34
  mass_t: 36
  speed_max_kn: 18
  speed_min_kn: -8.8
  rudder_max_deg: 35
  rudder_area_m2: 0.4
  rudder_coef: 3000.0
  rudder_hard_over_s: 9.8
  prop_coef: 500.0
  prop_diameter_m: 0.95
  rpm_max: 1049.7
  rpm_min: -1050
  engine_reversal_s: 4.1
  yaw_damping_per_s: 0.5
pilot_card: {}
notes: ""
