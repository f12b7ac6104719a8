<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="cuddle">
  <BehaviorTree ID="cuddle">
    <Sequence>
      <seen thing="cat"/>
      <pet thing="cat"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="pet">
      <input_port name="thing" type="std::string">Object</input_port>
    </Action>
    <Condition ID="seen">
      <input_port name="thing" type="std::string">Object</input_port>
    </Condition>
    <SubTree ID="cuddle"/>
  </TreeNodesModel>
</root>
