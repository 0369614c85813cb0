
inherit: base-drqn.yaml
env:
  costmap:
    slice_2d: true
    slice_min_height: 0.55
    slice_max_height: 0.65
