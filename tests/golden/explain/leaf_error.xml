<?xml version="1.0" encoding="UTF-8"?>
<!-- A leaf's error is its reason: an input port whose blackboard entry is empty. -->
<root BTCPP_format="4" main_tree_to_execute="unset">
  <BehaviorTree ID="unset">
    <Sequence>
      <at target="platform"/>
      <move_to target="{des}"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Condition ID="at">
      <input_port name="target" type="std::string"/>
    </Condition>
    <Action ID="move_to">
      <input_port name="target" type="std::string"/>
    </Action>
  </TreeNodesModel>
</root>
