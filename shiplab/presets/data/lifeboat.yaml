# Lifeboat of the thesis (Hupponen 2020): pilot card in appendix A.2, model values in table 5.1.
# The free coefficients (prop_coef, rudder_coef, yaw_damping_per_s) are fitted by
# tools/fit_thesis_presets.py (--write updates them); `notes` gives every source.
name: lifeboat
description: 16 m lifeboat, 36 t, two high-speed diesels (thesis appendix A.2, table 5.1)
ship:
  length_m: 16                  # card: length overall; table 5.1 row 1
  width_m: 5.34                 # card: breadth
  mass_t: 36                    # card: displacement (full load); table 5.1 row 2
  speed_max_kn: 18              # card: full ahead; table 5.1 row 10 (9.26 m/s)
  speed_min_kn: -8.8            # card: full astern; table 5.1 row 11 (-4.52 m/s)
  rudder_max_deg: 35            # card: maximum angle
  rudder_area_m2: 0.4           # table 5.1 row 3, all rudders together (not on the card)
  rudder_coef: 429.5            # K_rd [kg/m^3], fitted (table 5.1 row 5: 0.35, units unstated)
  rudder_hard_over_s: 9.8       # card: hard over to hard over, 2 pumps; table 5.1 row 4
  prop_coef: 206.1              # K_pt [kg/m^3], fitted (table 5.1 row 9: 0.85, units unstated)
  prop_diameter_m: 0.95         # table 5.1 row 6 (not on the card)
  rpm_max: 1049.7               # card: full ahead; table 5.1 row 7
  rpm_min: -1050                # card: full astern; table 5.1 row 8
  engine_reversal_s: 4.1        # card: emergency FAH to FAS
  yaw_damping_per_s: 0.3559     # b_y [1/s], fitted (not in the thesis)
pilot_card:
  source: thesis appendix A.2, pilot card "Life boat 2" of 22.10.2010 (full load), deep water
  cable_m: 185.2
  displacement_t: 36
  length_overall_m: 16
  breadth_m: 5.34
  draft_forward_m: 1.1
  draft_forward_extreme_m: 1.1
  draft_aft_m: 1.52
  draft_aft_extreme_m: 1.52
  air_draft_m: 8.64
  steering:
    device: normal balance rudder / 2
    rudder_max_deg: 35
    rudder_neutral_deg: 0
    hard_over_to_hard_over_s: 9.8     # 2 pumps
  main_engine:
    type: high speed diesel
    engines: 2
    propellers: 2
    propeller_type: FPP
    propeller_rotation: inward
    max_power_kw: 797.8               # 2 x 398.9 kW
    astern_power_pct_of_ahead: 80
    min_rpm: 469.25
    emergency_FAH_to_FAS_s: 4.1
  telegraph:
    - {order: Full Ahead, speed_kn: 18.0, power_kw: 399, rpm: 1049.7, pitch_ratio: 1}
    - {order: Half Ahead, speed_kn: 13.2, power_kw: 237, rpm: 882.4, pitch_ratio: 1}
    - {order: Slow Ahead, speed_kn: 10.1, power_kw: 131, rpm: 724, pitch_ratio: 1}
    - {order: Dead Slow Ahead, speed_kn: 7.6, power_kw: 62, rpm: 563.5, pitch_ratio: 1}
    - {order: Dead Slow Astern, speed_kn: -4.8, power_kw: 62, rpm: -563.5, pitch_ratio: 1}
    - {order: Slow Astern, speed_kn: -6.1, power_kw: 131, rpm: -724, pitch_ratio: 1}
    - {order: Half Astern, speed_kn: -7.4, power_kw: 237, rpm: -882.5, pitch_ratio: 1}
    - {order: Full Astern, speed_kn: -8.8, power_kw: 399, rpm: -1050, pitch_ratio: 1}
  turning_circle:                     # ordered engine 100 %, rudder 35 deg (starboard)
    engine_pct: 100
    rudder_deg: 35
    advance_cbl: 0.46
    transfer_cbl: 0.21
    tactical_diameter_cbl: 0.48
    advance_m: 85.2
    transfer_m: 38.9
    tactical_diameter_m: 88.9
  stopping:                           # head reach along the original heading
    FAH_to_FAS: {time_s: 7.25, head_reach_cbl: 0.22, head_reach_m: 40.7}
    HAH_to_HAS: {time_s: 6.2, head_reach_cbl: 0.13, head_reach_m: 24.1}
    SAH_to_SAS: {time_s: 6.2, head_reach_cbl: 0.08, head_reach_m: 14.8}
notes: |
  Sources.  Pilot card of thesis appendix A.2 (deep water; 1 cable = 185.2 m) and thesis table
  5.1.  Table 5.1 lost its row labels in the text; its eleven rows are read in the order of
  chapter 4.2's list of ship fields: length 16 m, mass 36 t, rudder area 0.4 (printed "m", taken
  as m^2 for both rudders), rudder time 9.8 s, rudder coefficient 0.35, propeller diameter
  0.95 m, max rpm 1049.7, min rpm -1050, propeller coefficient 0.85, max speed 9.26 m/s (18 kn),
  min speed -4.52 m/s (-8.8 kn).  Every row that is also on the card agrees with it (length,
  mass, rudder time, rpm, speeds), which confirms the reading; rudder area and propeller diameter
  are only in the table.  The table's coefficients 0.85 and 0.35 are in unstated units and give
  no sensible forces in SI (K_pt = 0.85 kg/m^3 would give 0.2 kN of thrust at full ahead, with
  rpm instead of rev/s 760 kN), so the SI coefficients were refitted.  The card gives no 360 deg
  time or final speed for this boat.

  Fit (tools/fit_thesis_presets.py).  prop_coef, rudder_coef and yaw_damping_per_s minimise the
  relative errors of advance, transfer, tactical diameter, stopping time and head reach
  (scipy least_squares over their logarithms, 1 s steps, figures interpolated between steps,
  position = the model's pivot point L/3 behind the bow); drag_coef is left to the model, so full
  ahead holds 18 kn.  K_pt / rho = 0.20 is a usual open-water thrust coefficient (51 kN at full
  ahead, close to 0.6 x 798 kW / 9.26 m/s), and 1 / b_y = 2.8 s is a Nomoto T' = 1.6.  The
  minimum is a shallow valley along rudder_coef / yaw_damping_per_s: fits from other starts end
  within about 2 % of these two values, their figures within 0.4 points of the errors below.
  Achieved (simulated vs card): advance 79.7 vs 85.2 m (-6.5 %), transfer 43.8 vs 38.9 m
  (+12.5 %), tactical diameter 81.1 vs 88.9 m (-8.7 %), stop 7.44 vs 7.25 s (+2.7 %), head reach
  39.4 vs 40.7 m (-3.3 %).  The boat loses little speed in the turn (17.2 kn after 360 deg, in
  31 s).

  What the model cannot reach (see also the oil tanker's notes).  (1) Turning: without sway the
  tactical diameter can exceed twice the transfer only through the speed lost in the turn; the
  card's ratio is 2.29, the fit reaches 1.85.  Refitting with the track of the midship point
  (--reference midship) gives advance, transfer and tactical diameter errors of -4.3 / +7.5 /
  -6.1 %.  (2) Crash stop: head reach / (start speed x stopping time) is 0.57 whatever K_pt (card
  0.61), so time and reach cannot both match.  (3) Astern: thrust is symmetric, so full astern
  rpm would give 18 kn astern; the card's -8.8 kn is held only by the speed_min_kn clip.  Ahead,
  steady speed is proportional to rpm, which gives 15.1 / 12.4 / 9.7 kn at the card's half /
  slow / dead slow ahead rpm (card 13.2 / 10.1 / 7.6 kn).
