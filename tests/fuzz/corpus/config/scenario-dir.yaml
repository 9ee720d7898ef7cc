mission:
  scenario_file: ../scenarios
