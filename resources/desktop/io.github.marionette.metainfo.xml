<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.marionette</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>MIT</project_license>
  <name>Marionette</name>
  <summary>Pose and animate robots with whole-body inverse kinematics</summary>
  <description>
    <p>
      Marionette loads any robot from URDF and lets you puppeteer it: drag its hands, feet, head
      or centre of mass in a 3-D view and a whole-body inverse-kinematics engine moves every joint
      live, keeping a prioritised stack of tasks, joint limits and closed kinematic loops.
    </p>
    <p>
      Poses become keyframed motions on a timeline, checked for joint, velocity and balance limits,
      and exported as joint trajectories (CSV, ROS 2 JointTrajectory, glTF) that real robots can play.
    </p>
  </description>
  <launchable type="desktop-id">io.github.marionette.desktop</launchable>
  <categories>
    <category>Graphics</category>
    <category>Science</category>
  </categories>
  <keywords>
    <keyword>robot</keyword>
    <keyword>URDF</keyword>
    <keyword>inverse kinematics</keyword>
    <keyword>animation</keyword>
  </keywords>
  <provides>
    <binary>marionette</binary>
    <binary>marionette-cli</binary>
    <mediatype>application/x-marionette-project</mediatype>
  </provides>
  <developer_name>The Marionette developers</developer_name>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-13">
      <description>
        <p>First release: URDF loading, kinematics and the command-line tool.</p>
      </description>
    </release>
  </releases>
</component>
