# Driving over terrain: an elevation grid (ESRI ASCII, same geometry as the map) gives the
# vehicle's z and, through the slope derived from it, a speed limit that drops on steep ground.
map: ../maps/open_terrain.yaml
elevation: ../maps/hill.asc
start: [2.0, 8.0]
goal: [28.0, 8.0]
vehicle:
  max_speed_mps: 2.0
  slope_slowdown_start_deg: 8.0
  max_slope_deg: 30.0
  min_slope_speed_factor: 0.25
