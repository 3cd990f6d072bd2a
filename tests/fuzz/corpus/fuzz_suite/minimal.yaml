cases:
  - scene: s.yaml
