%YAML:1.0
---
cameras:
  - name: 3
