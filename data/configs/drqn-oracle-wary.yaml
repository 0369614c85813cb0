# drqn-oracle.yaml with the wary oracle: its held paths keep oracle.unseen_margin from the true
# obstacles that the student's costmap does not show (unknown, or missed), so the moves it
# teaches are ones the student could have chosen from what it has seen.
inherit: drqn-oracle.yaml
oracle:
  unseen_margin: 0.10
