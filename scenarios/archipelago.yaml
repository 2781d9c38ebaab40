# An archipelago (map image in the default palette, 0.1 px/m: 8 km east-west, 6 km
# north-south) with a harbour whose breakwaters come from a GeoJSON file.  Written by
# tools/make_sample_maps.py: the routes keep 250 m from land.
scenarios:
  archipelago:
    ships:
    - id: tanker
      preset: oil_tanker
      position: [4350.1, 7651.5]
      heading_deg: 187.6
      speed_kn: 10
      waypoints:
      - [340.9, 7116.0]
      destination: [5137.1, 7553.5]
      autopilot: true
      sensors:
        lidar: {n_beams: 36, range_m: 1500}
        camera: true
    - id: boat
      preset: lifeboat
      position: [462.3, 6446.5]
      heading_deg: 12.0
      speed_kn: 8
      waypoints:
      - [4556.3, 7316.5]
      destination: [1716.1, 6491.0]
      autopilot: true
      agent: colreg              # avoids the tanker, which keeps to its autopilot
      sensors:
        ais: {range_m: 5000, noise_position_m: 5.0}
map: {image: archipelago.png, scale: 0.1}
land:
- {file: harbour.geojson}
simulation: {dt_s: 1.0, max_steps: 3600, collision_distance_m: 10.0}
