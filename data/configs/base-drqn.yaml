# The DRQN of cpu.yaml with the outlier filter's default k = 50 (how drqn-k50.bin and every
# comparison model were trained): base-dqn.yaml with the LSTM of 256 over 3 steps.
inherit: base-dqn.yaml
network: drqn
architecture:
  lstm_hidden: 256
