mission:
  steps: 10
  domain_id: 199
  time: realtime
network:
  radio:
    model: fading
