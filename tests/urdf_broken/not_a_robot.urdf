<?xml version="1.0"?>
<!-- Broken on purpose: the root element is not <robot> -->
<sdf version="1.6"><model name="m"/></sdf>
