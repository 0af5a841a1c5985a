%YAML:1.
 -l
:
-