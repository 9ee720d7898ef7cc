mission:
  steps: 10
  domain_id: 199
network:
  radio:
    model: fading
