<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="reach_mug">
  <BehaviorTree ID="approach">
    <move_to target="{target}"/>
  </BehaviorTree>
  <BehaviorTree ID="reach_mug">
    <Sequence>
      <move_to target="mug"/>
      <near target="mug"/>
      <SubTree ID="approach" target="mug"/>
      <SubTree ID="approach" target="counter"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="move_to">
      <input_port name="target" type="std::string">Location</input_port>
    </Action>
    <Condition ID="near">
      <input_port name="target" type="std::string">Location</input_port>
    </Condition>
    <SubTree ID="approach">
      <input_port name="target" type="std::string">Location</input_port>
    </SubTree>
    <SubTree ID="reach_mug"/>
  </TreeNodesModel>
</root>
