<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="Reach">
    <Fallback>
      <at where="{where}"/>
      <reach where="{where}"/>
    </Fallback>
  </BehaviorTree>
  <BehaviorTree ID="reach_shelf">
    <SubTree ID="Reach" where="shelf"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="reach">
      <input_port name="where" type="std::string">Location</input_port>
    </Action>
    <Condition ID="at">
      <input_port name="where" type="std::string">Location</input_port>
    </Condition>
    <SubTree ID="Reach">
      <input_port name="where" type="std::string">Location</input_port>
    </SubTree>
    <SubTree ID="reach_shelf"/>
  </TreeNodesModel>
</root>
