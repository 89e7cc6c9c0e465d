<!-- broun_hall.launch in Atrium Hall (config/atrium_hall): an atrium with four pillars, two
     corridors and a room; its objects are prints of scikit-image's sample photographs. Every
     argument of broun_hall.launch applies on the command line (demo:=true, localizer:=amcl
     map_server:=ros, ...); from another launch file, include broun_hall.launch with this file's
     world, library and map instead (roslaunch passes an include only the args it declares). -->
<launch>
  <arg name="world" default="$(find kidnap_recovery)/config/atrium_hall/world.yaml"/>
  <arg name="library" default="$(find kidnap_recovery)/config/atrium_hall/library.yaml"/>
  <arg name="map" default="$(find kidnap_recovery)/config/atrium_hall/map.yaml"/>
  <include file="$(dirname)/broun_hall.launch" pass_all_args="true"/>
</launch>
