<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="setup">
  <BehaviorTree ID="setup">
    <Sequence>
      <ready/>
      <configure tool="arm" count="3" gain="0.5" enabled="true" mode="fast" where="home" label="a &quot;b&quot; \ c"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="configure">
      <input_port name="tool" type="std::string">String</input_port>
      <input_port name="count" type="int" default="3">Int</input_port>
      <input_port name="gain" type="double" default="0.5">Float</input_port>
      <input_port name="enabled" type="bool" default="true">Bool</input_port>
      <input_port name="mode" type="std::string" default="fast">Mode: one of slow, fast</input_port>
      <input_port name="where" type="std::string" default="home">Location</input_port>
      <input_port name="label" type="std::string" default="a &quot;b&quot; \ c">String</input_port>
    </Action>
    <Condition ID="ready"/>
    <SubTree ID="setup"/>
  </TreeNodesModel>
</root>
