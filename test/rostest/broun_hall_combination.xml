<!-- One localizer:=/map_server:= combination of broun_hall.launch, started and checked
     (broun_hall_combination_checks.py): each node the choice names is the one publishing, and
     the start-up recovery is refined by that localizer. Included by
     broun_hall_<localizer>_<map_server>.test, one per combination but (amcl, ros), which
     recovery_amcl.test runs with kidnaps. -->
<launch>
  <arg name="localizer"/>
  <arg name="map_server"/>
  <include file="$(find kidnap_recovery)/launch/broun_hall.launch">
    <arg name="rviz" value="false"/>
    <arg name="seed" value="2"/>
    <arg name="localizer" value="$(arg localizer)"/>
    <arg name="map_server" value="$(arg map_server)"/>
  </include>

  <test test-name="broun_hall_combination_checks" pkg="kidnap_recovery"
        type="broun_hall_combination_checks.py" time-limit="150">
    <param name="localizer_node" value="$(eval '/localizer' if localizer == 'builtin' else '/amcl')"/>
    <param name="map_server_package" value="$(eval 'kidnap_recovery' if map_server == 'builtin' else 'map_server')"/>
  </test>
</launch>
