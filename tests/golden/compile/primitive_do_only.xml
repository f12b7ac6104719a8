<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="alert">
  <BehaviorTree ID="Beep">
    <beep times="{times}"/>
  </BehaviorTree>
  <BehaviorTree ID="alert">
    <SubTree ID="Beep" times="2"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="beep">
      <input_port name="times" type="int" default="1">Int</input_port>
    </Action>
    <SubTree ID="Beep">
      <input_port name="times" type="int">Int</input_port>
    </SubTree>
    <SubTree ID="alert"/>
  </TreeNodesModel>
</root>
