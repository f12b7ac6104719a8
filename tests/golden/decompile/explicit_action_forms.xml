<?xml version="1.0" encoding="UTF-8"?>
<!-- Explicit <Action ID>/<Condition ID> forms, as Groot2 writes them. -->
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <Condition ID="door_open"/>
      <Action ID="move_to" target="kitchen"/>
      <Fallback>
        <Condition ID="holding" item="cup"/>
        <Action ID="grasp" item="cup"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Condition ID="door_open"/>
    <Condition ID="holding">
      <input_port name="item" type="std::string"/>
    </Condition>
    <Action ID="move_to">
      <input_port name="target" type="std::string"/>
    </Action>
    <Action ID="grasp">
      <input_port name="item" type="std::string"/>
    </Action>
  </TreeNodesModel>
</root>
