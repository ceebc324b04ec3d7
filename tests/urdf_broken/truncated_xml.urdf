<?xml version="1.0"?>
<!-- Broken on purpose: the document ends inside an element -->
<robot name="broken">
  <link name="base"/>
  <link name="l1">
    <inertial>
