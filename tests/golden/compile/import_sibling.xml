<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="fetch_bolt">
  <BehaviorTree ID="grasp" _description="Grip `item` unless it is already held.">
    <Fallback>
      <holding item="{item}"/>
      <grip item="{item}" how="soft"/>
    </Fallback>
  </BehaviorTree>
  <BehaviorTree ID="fetch_bolt">
    <Sequence>
      <SubTree ID="grasp" item="bolt"/>
      <grip item="bolt" how="firm"/>
      <release/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="grip">
      <input_port name="item" type="std::string">Object</input_port>
      <input_port name="how" type="std::string" default="soft">Grip: one of soft, firm</input_port>
    </Action>
    <Action ID="release"/>
    <Condition ID="holding">
      <input_port name="item" type="std::string">Object</input_port>
    </Condition>
    <SubTree ID="fetch_bolt"/>
    <SubTree ID="grasp">
      <input_port name="item" type="std::string">Object</input_port>
    </SubTree>
  </TreeNodesModel>
</root>
