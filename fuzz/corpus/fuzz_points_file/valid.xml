<?xml version="1.0"?>
<opencv_storage>
<lines>
  <_ type_id="opencv-matrix"><rows>6</rows><cols>2</cols><dt>d</dt><data>179.657 419.542 143.868 357.265 123.908 288.267 120.922 216.502 135.079 146.084 165.57 81.049</data></_>
  <_ type_id="opencv-matrix"><rows>6</rows><cols>2</cols><dt>d</dt><data>150.053 163.231 201.696 128.474 260.121 106.989 321.979 100.008 383.723 107.93 441.814 130.302</data></_>
  <_ type_id="opencv-matrix"><rows>6</rows><cols>2</cols><dt>d</dt><data>507.494 232.746 480.158 293.958 439.056 346.918 386.542 388.59 325.629 416.585 259.806 429.299</data></_>
  <_ type_id="opencv-matrix"><rows>6</rows><cols>2</cols><dt>d</dt><data>465.954 388.253 391.736 407.267 315.124 408.094 240.512 390.687 172.176 356.043 114.034 306.148</data></_>
</lines>
</opencv_storage>
