# drqn-oracle.yaml with a finer first convolution: stride 2 (not 4) sees the 60x60 costmap at
# 27x27 positions 0.2 m apart, finer than the spare width of the office-like passage.
inherit: drqn-oracle.yaml
architecture:
  convs: [[16, 8, 2], [32, 4, 2], [32, 3, 1]]
