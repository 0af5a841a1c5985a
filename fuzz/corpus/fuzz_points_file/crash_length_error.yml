%YAML:1.
      s:2
      :