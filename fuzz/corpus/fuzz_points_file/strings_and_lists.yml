%YAML:1.0
---
lines:
   - "abc"
   - [ 1, 2, [ 3 ] ]
   - { rows: 2 }
