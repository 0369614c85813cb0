# The hand-tuned stack around the network (docs/controller.md): a grid planner on the robot's own
# map at the costmap memory's 0.05 m steers the network toward waypoints, a path tracker drives the
# narrow stretches of the planned path, DWA takes the wheel while the goal distance stalls, and the
# robot looks once round before it sets off.
controller:
  planner:
    enabled: true
    fine: true            # the episode map at the costmap memory's 0.05 m, copied cell by cell
    inflation: 0.225      # m; cells this near an obstacle are blocked
    clearance: 0.3        # m; band beyond the inflation that pays the clearance cost
    clearance_cost: 4     # per m at the inflation's edge
    unknown_cost: 1       # per m through UNKNOWN cells
    blocked_cost: 50      # per m through blocked cells
    lookahead: 1.0        # m along the path to the waypoint
    memory: true
    world_size: 20        # m
    start_shadow: 0.8     # m; the start's unseen near side planned as obstacle
    unknown_edge: 0.15    # m; unseen cells at an obstacle's edge planned as obstacle
  tracker:
    enabled: true
    clearance: 0.55       # m; a path point this near an obstacle is narrow
    horizon: 2.0          # m
    lookahead: 0.3        # m
    turn: 20              # degrees
    speed: 0.6            # m/s
  recovery:
    enabled: true
    controller: dwa
    window: 25            # steps
    progress: 0.3         # m per window
    steps: 15
    shield: false
  scan:
    enabled: true
    turn: 360             # degrees
  shield:
    enabled: false
