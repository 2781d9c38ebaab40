# Crude oil tanker of the thesis (Hupponen 2020): pilot card and wheelhouse poster in appendix A.1,
# model values in table 5.1.  The free coefficients (prop_coef, rudder_coef, yaw_damping_per_s)
# are fitted by tools/fit_thesis_presets.py (--write updates them); `notes` gives every source.
name: oil_tanker
description: 235 m crude oil tanker, 64 830 t, slow-speed diesel (thesis appendix A.1, table 5.1)
ship:
  length_m: 235                 # card: length overall; table 5.1 row 1
  width_m: 42                   # card: breadth
  mass_t: 64830                 # card: displacement; table 5.1 row 2
  speed_max_kn: 15.6            # card: 100 % telegraph; table 5.1 row 10 (8.03 m/s)
  speed_min_kn: -6.2            # card: -80 % telegraph (full astern); table 5.1 row 11 (-3.19 m/s)
  rudder_max_deg: 35            # card: maximum angle
  rudder_area_m2: 17.5          # table 5.1 row 3 (not on the card)
  rudder_coef: 1504             # K_rd [kg/m^3], fitted (table 5.1 row 5: 1.1, units unstated)
  rudder_hard_over_s: 11.8      # card: hard over to hard over, 2 pumps (table 5.1 row 4: 360 s)
  prop_coef: 228.7              # K_pt [kg/m^3], fitted (table 5.1 row 9: 0.882, units unstated)
  prop_diameter_m: 7.0          # table 5.1 row 6 (not on the card)
  rpm_max: 103.7                # card: 100 % telegraph; table 5.1 row 7
  rpm_min: -88.2                # card: -80 % telegraph (full astern); table 5.1 row 8
  engine_reversal_s: 37.2       # card: emergency FAH to FAS
  yaw_damping_per_s: 0.02413    # b_y [1/s], fitted (not in the thesis)
pilot_card:
  source: thesis appendix A.1, pilot card of 08.04.2011 (load condition 0), deep water
  cable_m: 185.2
  displacement_t: 64830
  length_overall_m: 235
  breadth_m: 42
  draft_forward_m: 7.14
  draft_forward_extreme_m: 7.14
  draft_aft_m: 9.36
  draft_aft_extreme_m: 9.36
  air_draft_m: 48.14
  steering:
    device: semisuspended rudder / 1
    rudder_max_deg: 35
    rudder_neutral_deg: -0.01
    hard_over_to_hard_over_s: 11.8    # 2 pumps
  main_engine:
    type: slow speed diesel
    engines: 1
    propellers: 1
    propeller_type: CPP
    propeller_rotation: right
    max_power_kw: 14610
    astern_power_pct_of_ahead: 50.76
    min_rpm: 40
    emergency_FAH_to_FAS_s: 37.2
  telegraph:
    - {order: "100 %", speed_kn: 15.6, power_kw: 14610, rpm: 103.7, pitch_ratio: 0.73}
    - {order: "80 %", speed_kn: 13.2, power_kw: 10152, rpm: 86, pitch_ratio: 0.73}
    - {order: "60 %", speed_kn: 11.0, power_kw: 7534, rpm: 72, pitch_ratio: 0.73}
    - {order: "40 %", speed_kn: 9.3, power_kw: 5710, rpm: 60, pitch_ratio: 0.73}
    - {order: "20 %", speed_kn: 3.1, power_kw: 4577, rpm: 40, pitch_ratio: 0.37}
    - {order: "-20 %", speed_kn: -1.7, power_kw: 4225, rpm: 40, pitch_ratio: -0.4}
    - {order: "-40 %", speed_kn: -4.3, power_kw: 7023, rpm: 61, pitch_ratio: -0.56}
    - {order: "-60 %", speed_kn: -5.1, power_kw: 9351, rpm: 72, pitch_ratio: -0.56}
    - {order: "-80 %", speed_kn: -6.2, power_kw: 13869, rpm: 88.2, pitch_ratio: -0.56}
  turning_circle:                     # ordered engine 100 %, rudder 35 deg (starboard)
    engine_pct: 100
    rudder_deg: 35
    advance_cbl: 4.56
    transfer_cbl: 2.71
    tactical_diameter_cbl: 6.55
    advance_m: 844.5
    transfer_m: 501.9
    tactical_diameter_m: 1213.1
    # Wheelhouse poster (its text extraction is garbled): the deep-water rows, recognised by their
    # advance/transfer 4.57/2.72 cbl next to the card's 4.56/2.71, give the time for 360 deg and
    # the final speed, read as 708.6 s and 9 kn (the speed may be 10 kn).  Checks, not fitted.
    final_time_s: 708.6
    final_speed_kn: 9.0
  stopping:                           # head reach along the original heading
    FAH_to_FAS: {time_s: 355.6, head_reach_cbl: 6.44, head_reach_m: 1192.7}
    HAH_to_HAS: {time_s: 408.6, head_reach_cbl: 6.28, head_reach_m: 1163.1}
    SAH_to_SAS: {time_s: 469.6, head_reach_cbl: 5.96, head_reach_m: 1103.8}
notes: |
  Sources.  Pilot card and wheelhouse poster of thesis appendix A.1 (deep water; 1 cable =
  185.2 m) and thesis table 5.1.  Table 5.1 lost its row labels in the text; its eleven rows are
  read in the order of chapter 4.2's list of ship fields: length 235 m, mass 64830 t, rudder area
  17.5 (printed "m", taken as m^2), rudder time 360 s, rudder coefficient 1.1, propeller diameter
  7 m, max rpm 103.7, min rpm -88.2, propeller coefficient 0.882, max speed 8.03 m/s (15.6 kn),
  min speed -3.19 m/s (-6.2 kn).  Every row that is also on the card agrees with it (length,
  mass, rpm, speeds), which confirms the reading, except the rudder time: 360 s contradicts the
  card's hard-over-to-hard-over 11.8 s, and the card's value is used.  Rudder area and propeller
  diameter are only in the table.  The table's coefficients 0.882 and 1.1 are in unstated units
  and give no sensible forces in SI: K_pt = 0.882 kg/m^3 would give 6.3 kN of thrust at full
  ahead (with rpm instead of rev/s, 23 MN), and K_rd = 1.1 kg/m^3 a rudder force of about 0.8 kN
  for a 65 000 t ship.  The SI coefficients were therefore refitted.

  Fit (tools/fit_thesis_presets.py).  prop_coef, rudder_coef and yaw_damping_per_s minimise the
  relative errors of advance, transfer, tactical diameter, stopping time and head reach
  (scipy least_squares over their logarithms, 1 s steps, figures interpolated between steps,
  position = the model's pivot point L/3 behind the bow); drag_coef is left to the model, so full
  ahead holds 15.6 kn.  The fitted values are physically plausible: K_pt / rho = 0.22 is a usual
  open-water thrust coefficient K_T (1.64 MN at full ahead), K_rd = 1504 kg/m^3 is 0.5 rho times a
  normal-force slope of 2.9 per radian, and 1 / b_y = 41 s is a Nomoto T' = 1.4.
  Achieved (simulated vs card): advance 794.6 vs 844.5 m (-5.9 %), transfer 565.9 vs 501.9 m
  (+12.7 %), tactical diameter 1088.6 vs 1213.1 m (-10.3 %), stop 340.6 vs 355.6 s (-4.2 %), head
  reach 1242.7 vs 1192.7 m (+4.2 %).  Checks, not fitted: 360 deg in 506.5 s vs 708.6 s (-28.5 %)
  at 13.4 kn vs 9-10 kn.

  What the model cannot reach.  (1) Turning: the model has no sway, so the tracked point has no
  drift angle and the tactical diameter can only exceed twice the transfer through the speed lost
  in the turn (the steady radius b_y M L / (6 K_rd A u delta) grows as the ship slows).  The card's
  ratio is 2.42; the fit reaches 1.92.  More rudder drag would raise the ratio and the 360 deg time
  but needs a larger b_y to keep the circle, which cuts the advance: fitting the poster's 360 deg
  time and speed as well gives advance -27 %, transfer +11 %, tactical diameter -2 %, 360 deg time
  +4 %, speed 10.3 kn, stop -3 %, head reach +6 %.  Refitting with the track of the midship point
  (L/6 behind the pivot point; the IMO definitions use it; --reference midship) gives advance,
  transfer and tactical diameter errors of -3.3 / +7.4 / -6.1 %.  (2) Crash stop: with drag_coef
  tied to K_pt the surge equation has a single time scale, and head reach / (start speed x stopping
  time) is 0.455 whatever K_pt (card 0.418), so time and reach cannot both match (-4.2 / +4.2 %).
  (3) Astern: thrust is symmetric, so full astern rpm would give 13.3 kn astern; the card's -6.2 kn
  is held only by the speed_min_kn clip.  Ahead, steady speed is proportional to rpm: 12.9 / 10.8 /
  9.0 kn at the card's 80 / 60 / 40 % rpm (card 13.2 / 11.0 / 9.3 kn).  The thesis itself
  reports 850 m advance, 500 m transfer, 1180 m tactical diameter, 708 s for the circle, and a
  stop of 377 s at 1193 m.
