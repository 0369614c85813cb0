# The configuration of the shipped model: cpu-2h.yaml, the one command that trains within two
# hours inside the main job's controller (docs/training.md, "One command in two hours").
inherit: cpu-2h.yaml
