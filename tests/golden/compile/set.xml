<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="tour">
  <BehaviorTree ID="visit">
    <Sequence>
      <SetBlackboard output_key="target" value="{first}"/>
      <go to="{target}"/>
      <SetBlackboard output_key="target" value="shelf"/>
      <go to="{target}"/>
      <SetBlackboard output_key="greeting" value="hi &quot;there&quot;"/>
      <say text="{greeting}"/>
      <SetBlackboard output_key="n" value="3"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="tour">
    <SubTree ID="visit" first="floor"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="go">
      <input_port name="to" type="std::string">Location</input_port>
    </Action>
    <Action ID="say">
      <input_port name="text" type="std::string">String</input_port>
    </Action>
    <SubTree ID="tour"/>
    <SubTree ID="visit">
      <input_port name="first" type="std::string">Location</input_port>
    </SubTree>
  </TreeNodesModel>
</root>
