<?xml version="1.0"?>
<opencv_storage>
<imagelist>
"left_01.png"
"right_01.png"
"left_02.png"
"right_02.png"
"left_03.png"
"right_03.png"
"left_04.png"
"right_04.png"
</imagelist>
</opencv_storage>
