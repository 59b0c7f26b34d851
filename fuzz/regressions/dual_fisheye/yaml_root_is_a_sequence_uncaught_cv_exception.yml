%YAML:1.0
- radius: 300
