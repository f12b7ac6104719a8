<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="leave">
  <BehaviorTree ID="Open">
    <Fallback>
      <is_open where="{where}"/>
      <push where="{where}"/>
    </Fallback>
  </BehaviorTree>
  <BehaviorTree ID="leave">
    <Sequence>
      <SubTree ID="Open" where="door"/>
      <is_open where="door"/>
      <SubTree ID="Open" where="door"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="push">
      <input_port name="where" type="std::string">Location</input_port>
    </Action>
    <Condition ID="is_open">
      <input_port name="where" type="std::string">Location</input_port>
    </Condition>
    <SubTree ID="Open">
      <input_port name="where" type="std::string">Location</input_port>
    </SubTree>
    <SubTree ID="leave"/>
  </TreeNodesModel>
</root>
