source: sim:figure_eight
dds:
  domain_id: 7
  namespace: loc
dashboard:
  enabled: true
  port: 0
