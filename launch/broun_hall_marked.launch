<!-- broun_hall.launch in the marked Broun Hall (config/broun_hall_marked): the places the
     marking planner chose on Broun Hall's map and `kidnap_recovery world` hung there, the
     library as hung (world_library.yaml, with the camera's photos). The robot localizes against
     Broun Hall's map, not the traced world. Every argument of broun_hall.launch applies on the
     command line (demo:=true, ...); from another launch file, include broun_hall.launch with
     this file's world, library and map instead (roslaunch passes an include only the args it
     declares). -->
<launch>
  <arg name="world" default="$(find kidnap_recovery)/config/broun_hall_marked/world.yaml"/>
  <arg name="library" default="$(find kidnap_recovery)/config/broun_hall_marked/world_library.yaml"/>
  <arg name="map" default="$(find kidnap_recovery)/config/broun_hall_marked/map.yaml"/>
  <include file="$(dirname)/broun_hall.launch" pass_all_args="true"/>
</launch>
