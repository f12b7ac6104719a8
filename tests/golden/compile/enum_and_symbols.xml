<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="tidy">
  <BehaviorTree ID="tidy">
    <Sequence>
      <paint item="cup" colour="green"/>
      <place item="plate" where="shelf" side="right"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="paint">
      <input_port name="item" type="std::string">Object</input_port>
      <input_port name="colour" type="std::string">Colour: one of red, green, blue</input_port>
    </Action>
    <Action ID="place">
      <input_port name="item" type="std::string">Object</input_port>
      <input_port name="where" type="std::string">Location</input_port>
      <input_port name="side" type="std::string">Side: one of left, right</input_port>
    </Action>
    <SubTree ID="tidy"/>
  </TreeNodesModel>
</root>
