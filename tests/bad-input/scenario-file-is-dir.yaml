experiment:
  scenario_file: ../../configs/scenarios
