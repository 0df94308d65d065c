# A complete world file exercising every section (test input).
name: small_cupboard
urdf: cupboard.urdf
floor_z_m: 0.0
roi:
  texels_per_m: 100
  surfaces:
    - name: shelf_top
      link: body
      box: {center_m: [0.0, 0.0, 0.51], size_m: [0.4, 0.6, 0.0]}
    - name: drawer_inside
      link: drawer
      box: {center_m: [0.0, 0.0, 0.0], size_m: [0.3, 0.5, 0.1]}
      faces: [+z, -x]
    - name: back_panel
      link: body
      quad_m: [[-0.2, -0.3, 0.0], [-0.2, 0.3, 0.0], [-0.2, 0.3, 1.0], [-0.2, -0.3, 1.0]]
    - name: shelf_visual
      link: body
      visual: shelf
articulations:
  - name: door
    joint: door_hinge
    closed: 0.0
    open: -1.5707963
    initial: 0.0
    cost: {fixed: 0.5, per_unit: 1.0}
    kind: door
  - name: drawer
    joint: drawer_slide
    handle_m: [0.18, 0.0, 0.0]
    kind: drawer
reachable:
  - name: floor_area
    type: plane
    min_m: [-2.0, -2.0]
    max_m: [2.0, 2.0]
    height_range_m: [1.2, 1.6]
  - {name: arm, type: sphere, center_m: [0.5, 0.0, 1.0], radius_m: 0.8}
robot:
  footprint_radius_m: 0.25
  height_band_m: [0.02, 1.8]
  initial_pose: {x_m: 1.5, y_m: 0.0, yaw_deg: 180}
  camera:
    fov_h_deg: 90
    width_px: 800
    height_px: 400
    near_m: 0.05
    far_m: 3.5
    pan_deg: [-90, 90]
    tilt_deg: [-45, 60]
panorama_anchors:
  - {name: door_edge, link: door, position_m: [0.0, 0.6, 0.5]}
costs:
  alpha: 1.0
  gain_per_texel: 2.0e-4
  beta: 1.0
  travel_cost_per_m: 0.2
  inflation_weight: 1.0
grid:
  resolution_m: 0.05
  inflation_radius_m: 0.6
  cost_scaling_factor: 10.0
