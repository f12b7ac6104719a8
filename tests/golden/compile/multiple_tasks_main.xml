<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="evening">
  <BehaviorTree ID="morning">
    <lamp on="false"/>
  </BehaviorTree>
  <BehaviorTree ID="evening">
    <lamp on="true"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="lamp">
      <input_port name="on" type="bool">Bool</input_port>
    </Action>
    <SubTree ID="evening"/>
    <SubTree ID="morning"/>
  </TreeNodesModel>
</root>
