<?xml version="1.0" encoding="utf-8"?>
<!-- KNTU planar cables in CASPR's model format, written for cdpr's importer tests from the
     numbers CASPR publishes for this robot (repository darwinlau/CASPR,
     data/model_config/models/SCDM/planar_manipulators/KNTU_planar/). CASPR is
     Copyright (c) 2017, Darwin Lau, BSD 3-Clause License (see
     examples/robots/caspr/LICENSE-CASPR). -->
<cables default_cable_set="original">
  <cable_set id="original">
    <cable_ideal name="cable 1" attachment_reference="com">
      <properties>
        <force_min>0.001</force_min>
        <force_max>60</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>-1.12 -1.05 0.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>-0.15 0.0 0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 2" attachment_reference="com">
      <properties>
        <force_min>0.001</force_min>
        <force_max>60</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>-1.12 1.05 0.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>-0.15 0.0 0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 3" attachment_reference="com">
      <properties>
        <force_min>0.001</force_min>
        <force_max>60</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>1.12 -1.05 0.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.15 0.0 0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 4" attachment_reference="com">
      <properties>
        <force_min>0.001</force_min>
        <force_max>60</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>1.12 1.05 0.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.15 0.0 0</location>
        </attachment>
      </attachments>
    </cable_ideal>
  </cable_set>
</cables>
