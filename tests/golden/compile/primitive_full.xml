<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="go_home">
  <BehaviorTree ID="Dock">
    <Sequence>
      <powered/>
      <Fallback>
        <docked where="{where}"/>
        <drive_to where="{where}"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="go_home">
    <SubTree ID="Dock" where="dock"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="drive_to">
      <input_port name="where" type="std::string">Location</input_port>
    </Action>
    <Condition ID="docked">
      <input_port name="where" type="std::string">Location</input_port>
    </Condition>
    <Condition ID="powered"/>
    <SubTree ID="Dock">
      <input_port name="where" type="std::string">Location</input_port>
    </SubTree>
    <SubTree ID="go_home"/>
  </TreeNodesModel>
</root>
