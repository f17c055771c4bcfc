<?xml version="1.0"?>
<opencv_storage>
<imagelist><?xml version
=