<?xml version="1.0" encoding="UTF-8"?>
<!-- The assembly cell's own reason: move_to a target the cell does not have. -->
<root BTCPP_format="4" main_tree_to_execute="go_nowhere">
  <BehaviorTree ID="go_nowhere">
    <Sequence>
      <pump_ready/>
      <Fallback>
        <at target="nowhere"/>
        <move_to target="nowhere"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Condition ID="pump_ready"/>
    <Condition ID="at">
      <input_port name="target" type="std::string"/>
    </Condition>
    <Action ID="move_to">
      <input_port name="target" type="std::string"/>
    </Action>
  </TreeNodesModel>
</root>
