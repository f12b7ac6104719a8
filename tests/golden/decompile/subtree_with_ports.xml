<?xml version="1.0" encoding="UTF-8"?>
<!-- A subtree with remapped ports: parameters of a skill. -->
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Carry">
    <Sequence>
      <pick item="{item}"/>
      <drop where="{to}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Main">
    <SubTree ID="Carry" item="box" to="shelf"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="pick">
      <input_port name="item" type="std::string"/>
    </Action>
    <Action ID="drop">
      <input_port name="where" type="std::string"/>
    </Action>
    <SubTree ID="Carry">
      <input_port name="item" type="std::string"/>
      <input_port name="to" type="std::string"/>
    </SubTree>
  </TreeNodesModel>
</root>
