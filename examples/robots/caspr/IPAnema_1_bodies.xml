<?xml version="1.0" encoding="utf-8"?>
<!-- IPAnema 1 (Fraunhofer IPA, fully constrained, 8 cables) bodies in CASPR's model format, written for cdpr's importer tests from the numbers
     CASPR publishes for this robot (repository darwinlau/CASPR,
     data/model_config/models/SCDM/spatial_manipulators/IPAnema_1/). CASPR is
     Copyright (c) 2017, Darwin Lau, BSD 3-Clause License (see LICENSE-CASPR beside
     this file). -->
<bodies_system>
  <links display_range="-8 8 -6 6 0 6" view_angle="-37 32">
    <link_rigid num="1" name="IPAnema 1 (Fraunhofer IPA)">
      <joint type="SPATIAL_EULER_XYZ" q_initial="0 0 1.0 0 0 0"/>
      <physical>
        <mass>25.0</mass>
        <com_location>0.0 0.0 0.0</com_location>
        <end_location>0.0 0.0 0.0</end_location>
        <inertia ref="com">
          <Ixx>14.0</Ixx>
          <Iyy>14.0</Iyy>
          <Izz>14.0</Izz>
          <Ixy>0.0</Ixy>
          <Ixz>0.0</Ixz>
          <Iyz>0.0</Iyz>
        </inertia>
      </physical>
      <parent>
        <num>0</num>
        <location>0.0 0.0 0.0</location>
      </parent>
    </link_rigid>
  </links>
</bodies_system>
