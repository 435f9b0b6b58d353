# A fixed pad with a 1.5 s time limit: the episode ends by truncation (the Python tests' time limit).
extends: ../../../scenarios/library/paper_fixed_target.yaml
task:
  time_limit: 1.5
