extends: ../../../scenarios/library/paper_fixed_target.yaml
task:
  time_limit: -3
