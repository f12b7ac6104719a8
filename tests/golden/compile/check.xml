<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="inspect">
  <BehaviorTree ID="inspect">
    <Sequence>
      <calibrated/>
      <look/>
      <visible where="shelf"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="look"/>
    <Condition ID="calibrated"/>
    <Condition ID="visible">
      <input_port name="where" type="std::string">Location</input_port>
    </Condition>
    <SubTree ID="inspect"/>
  </TreeNodesModel>
</root>
