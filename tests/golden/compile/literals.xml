<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="values">
  <BehaviorTree ID="values">
    <Sequence>
      <set_int v="42"/>
      <set_int v="-7"/>
      <set_int v="3"/>
      <set_float v="0.25"/>
      <set_float v="-0.0015"/>
      <set_float v="0.5"/>
      <set_float v="2.0"/>
      <set_float v="10"/>
      <set_bool v="true"/>
      <set_bool v="false"/>
      <set_text v="tab&#9;here, newline&#10;there, quote &quot; backslash \"/>
      <set_text v=""/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="set_bool">
      <input_port name="v" type="bool">Bool</input_port>
    </Action>
    <Action ID="set_float">
      <input_port name="v" type="double">Float</input_port>
    </Action>
    <Action ID="set_int">
      <input_port name="v" type="int">Int</input_port>
    </Action>
    <Action ID="set_text">
      <input_port name="v" type="std::string">String</input_port>
    </Action>
    <SubTree ID="values"/>
  </TreeNodesModel>
</root>
