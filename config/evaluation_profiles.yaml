# The evaluation's profiles (kidnap_recovery evaluate --profile NAME, --perturb PART[,PART]).
# Each part is one seeded perturbation of what the recovery is given, or of the world it runs
# in; its sizes are here. The recovery is never told any of them. Every part draws from its own
# random stream, seeded with the evaluation's seed, so switching one part on or off does not
# change what another draws. What each part does: docs/evaluation.md, "Profiles".
# Units: metres, degrees, fractions (0-1), grey-level gains.
parts:
  survey:                    # the library's marker and object poses measured by hand (a tape measure)
    sigma_xy: 0.03           # m, per axis, of each marker's (and second marker's) x, y
    sigma_z: 0.02            # m, of its height
    sigma_yaw_deg: 2.0       # of the direction it faces
    layout_sigma_xy: 0.03    # m, per axis, of each layout object's x, y (0 0 0: the layout as hung)
    layout_sigma_z: 0.02     # m, of its height
    layout_sigma_yaw_deg: 2.0  # of the direction it faces
  calibration:               # the camera model the recovery is given is not the camera
    focal_pct: 2.0           # fx and fy off together by up to this (uniform)
    aspect_pct: 0.2          # and their ratio fx/fy by up to this
    principal_px: 10.0       # cx, cy each off by up to this (uniform)
    distortion: [-0.04, 0.015, 0.0, 0.0, 0.0]  # the lens's (k1 k2 p1 p2 k3); the model has none
    mount_sigma_xyz: 0.01    # m, the camera's mount on the robot, per axis
    mount_sigma_yaw_deg: 1.0
    mount_sigma_pitch_deg: 0.5
  mapping:                   # the map is made by a simulated mapping run, not drawn from the world
    spacing: 2.5             # m between the mapping run's stops (jittered)
    beams: 180               # per stop, over a full turn
    range_sigma: 0.02        # m, range noise
    pose_sigma: 0.03         # m, where the mapper thinks each stop was (and 1/10 of it in rad)
    dropout: 0.4             # share of returns lost (dark, glossy or glass surfaces)
    furniture: 10            # boxes along the walls while mapping (and still there): unknown behind
    flip_doors: true         # every door in the world (world.yaml `doors`) mapped in the other state
  clutter:                   # what the map lacks: boxes on the floor, people in the way
    boxes: 8                 # along the walls, 0.3-0.6 m, 0.4-0.8 m tall
    people_per_place: 2      # 1.5-8 m in front of each place's trigger
    walking: 0.5             # share of them walking to and fro through there (the rest stand)
    walk_speed: 1.2          # m/s
    walk_length: 6.0         # m at most, and 0.5 m short of any wall or obstacle
    walk_interval: 30.0      # s they walk on between two kidnaps
    restand: true            # the standing people drawn again at each kidnap (false: once a run)
  lighting:                  # not the light the library's photos were taken in
    exposure: 0.75           # gain on the whole frame
    white_balance_bgr: [0.9, 1.0, 1.1]
    lamps_off: 0.5           # share of places whose ceiling lamp (over the trigger) is off
    lamp_radius: 3.0         # m, the walls it no longer lights
    lamp_dim: 0.55           # the brightness left there
  relief:                    # objects that stand out from the wall (a chair, a fire extinguisher)
    objects: [fire_extinguisher, road_block, chair_2, turtlebot]  # world object labels
    fold_deg: 30             # the picture folded about its centre line, one half turned out
profiles:
  ideal: []
  realistic: [survey, calibration, mapping, clutter, lighting, relief]
