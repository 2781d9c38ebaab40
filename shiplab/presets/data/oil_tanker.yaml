name: oil_tanker
description: 235 m crude oil tanker, 64 830 t, single slow-speed diesel (thesis appendix A.1, table 5.1)
ship:
  length_m: 235
  width_m: 42
  mass_t: 64830
  speed_max_kn: 15.6
  speed_min_kn: -6.2
  rudder_max_deg: 35
  rudder_area_m2: 17.5
  rudder_coef: 3000.0
  rudder_hard_over_s: 11.8
  prop_coef: 238.5
  prop_diameter_m: 7.0
  rpm_max: 103.7
  rpm_min: -88.2
  engine_reversal_s: 37.2
  yaw_damping_per_s: 0.02
pilot_card: {}
notes: ""
