<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="nudge">
  <BehaviorTree ID="nudge">
    <Sequence>
      <jog axis="x" distance="0.1" speed="0.5"/>
      <jog axis="y" distance="0.3" speed="0.2"/>
      <jog axis="z" distance="-0.25" speed="1.0"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="jog">
      <input_port name="axis" type="std::string">Axis: one of x, y, z</input_port>
      <input_port name="distance" type="double">Float</input_port>
      <input_port name="speed" type="double">Float</input_port>
    </Action>
    <SubTree ID="nudge"/>
  </TreeNodesModel>
</root>
