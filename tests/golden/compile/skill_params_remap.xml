<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="shelve">
  <BehaviorTree ID="carry">
    <Sequence>
      <pick item="{item}"/>
      <drop where="{to}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="carry_twice">
    <Sequence>
      <SubTree ID="carry" item="{item}" to="{first}"/>
      <SubTree ID="carry" item="{item}" to="{second}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="shelve">
    <SubTree ID="carry_twice" item="box" first="floor" second="shelf"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="drop">
      <input_port name="where" type="std::string">Location</input_port>
    </Action>
    <Action ID="pick">
      <input_port name="item" type="std::string">Object</input_port>
    </Action>
    <SubTree ID="carry">
      <input_port name="item" type="std::string">Object</input_port>
      <input_port name="to" type="std::string">Location</input_port>
    </SubTree>
    <SubTree ID="carry_twice">
      <input_port name="item" type="std::string">Object</input_port>
      <input_port name="first" type="std::string">Location</input_port>
      <input_port name="second" type="std::string">Location</input_port>
    </SubTree>
    <SubTree ID="shelve"/>
  </TreeNodesModel>
</root>
