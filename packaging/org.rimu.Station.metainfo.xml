<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: GPL-3.0-or-later -->
<component type="desktop-application">
  <id>org.rimu.Station</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>GPL-3.0-or-later</project_license>
  <name>RIMU Station</name>
  <summary>Ground station and lab bench for redundant MEMS IMUs</summary>
  <description>
    <p>
      RIMU Station connects to a redundant inertial measurement unit — several MEMS boards on a
      cube, read by a microcontroller — over USB serial, plots every board's channels live,
      characterises each axis with the overlapping Allan deviation, computes fusion weights from
      bias instability and random walk, exports them for the firmware, and compares the fused
      attitude with a reference AHRS.
    </p>
    <p>
      It ships with a built-in virtual cube, so everything can be tried without hardware, and with
      the rimu command line for lab PCs without a display.
    </p>
  </description>
  <launchable type="desktop-id">org.rimu.Station.desktop</launchable>
  <url type="homepage">https://example.org/rimu</url>
  <developer_name>RIMU developers</developer_name>
  <categories>
    <category>Science</category>
    <category>Engineering</category>
  </categories>
  <provides>
    <binary>rimu-station</binary>
    <binary>rimu</binary>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-14">
      <description>
        <p>First release: the RIMU protocol and decoders, the virtual cube, the Allan engine.</p>
      </description>
    </release>
  </releases>
</component>
