<library path="lib/libmps_sim_nodelet">
  <class name="mps_sim/SimNodelet" type="mps_sim::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>MPS simulation of blood, vessel and tools (same wrapper as mps_sim_node).</description>
  </class>
</library>
